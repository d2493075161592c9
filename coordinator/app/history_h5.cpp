#include "history_h5.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/h5.hpp"

namespace thinfsi::coordinator {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string item; std::getline(in, item, ',');)
    out.push_back(item);
  return out;
}

}  // namespace

void write_history_h5(const std::string& csv, const std::string& h5) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv + ": cannot read the history");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(csv + ": empty history");
  const std::vector<std::string> names = split(line);
  std::vector<std::vector<double>> columns(names.size());
  std::map<std::string, std::map<std::string, double>> codes;  // text column -> value -> code
  const std::map<std::string, double> phases{{"held", 0.0}, {"coupled", 1.0}};
  codes["phase"] = phases;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split(line);
    if (cells.size() != names.size()) continue;  // a line cut by a crash
    for (std::size_t c = 0; c < names.size(); ++c) {
      double v = 0;
      try {
        std::size_t used = 0;
        v = std::stod(cells[c], &used);
        if (used != cells[c].size()) throw std::invalid_argument("text");
      } catch (const std::exception&) {  // a text column: its code
        auto& map = codes[names[c]];
        const auto it = map.find(cells[c]);
        v = it != map.end() ? it->second : (map[cells[c]] = double(map.size()));
      }
      columns[c].push_back(v);
    }
  }
  thinfsi::common::H5Writer out(h5);
  for (std::size_t c = 0; c < names.size(); ++c) {
    out.write("history/" + names[c], columns[c], {columns[c].size()});
    if (const auto it = codes.find(names[c]); it != codes.end()) {
      std::string legend;
      for (const auto& [text, code] : it->second)
        legend += (legend.empty() ? "" : ", ") + std::to_string(int(code)) + " = " + text;
      out.write_attr("history/" + names[c], "codes", legend);
    }
  }
  out.write_attr("/", "source", std::string("history.csv of a thinfsi coupled run"));
  out.commit();
}

}  // namespace thinfsi::coordinator
