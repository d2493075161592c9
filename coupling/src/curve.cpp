// CURVE keys and key files, and the ZAP handler (ZeroMQ RFC 27).
#include "coupling/curve.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <stdexcept>

#include "coupling/uninterrupted.hpp"

namespace thinfsi::coupling {
namespace {

namespace fs = std::filesystem;

void write_file(const std::string& path, const std::string& text, mode_t mode, bool overwrite) {
  if (overwrite) ::unlink(path.c_str());
  // O_EXCL with the mode: the file never exists with wider permissions, not even for a moment.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, mode);
  if (fd < 0) {
    if (errno == EEXIST)
      throw std::invalid_argument(path +
                                  " exists; keep the run's keys, or pass --force to "
                                  "replace them (every peer then needs the new ones)");
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
  const ssize_t n = ::write(fd, text.data(), text.size());
  const bool ok = n == static_cast<ssize_t>(text.size()) && ::fchmod(fd, mode) == 0;
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

std::string key_text(const CurveKeyPair& k, bool with_secret, const char* who) {
  std::string t = std::string("# thinfsi CURVE key of the ") + who + " (docs/security.md)\n";
  if (with_secret) t += "# secret: readable by its owner only; copy it only to that host\n";
  t += "public-key = " + k.public_key + "\n";
  if (with_secret) t += "secret-key = " + k.secret_key + "\n";
  return t;
}

bool valid_z85_key(const std::string& k) {
  std::array<std::uint8_t, 32> bin{};
  return k.size() == 40 && zmq_z85_decode(bin.data(), k.c_str()) != nullptr;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

}  // namespace

CurveKeyPair generate_curve_keys() {
  char pub[41], sec[41];
  if (zmq_curve_keypair(pub, sec) != 0)
    throw std::runtime_error(std::string("cannot make a CURVE key pair: ") +
                             zmq_strerror(zmq_errno()) +
                             " (libzmq must be built with libsodium; Debian's is)");
  return {pub, sec};
}

std::string fluid_key_name() {
  return "fluid";
}
std::string structure_key_name(int index) {
  return "structure-" + std::to_string(index);
}

std::vector<std::string> write_key_folder(const std::string& dir, bool overwrite, int structures) {
  if (structures < 1)
    throw std::invalid_argument("a run has at least one structure; got " +
                                std::to_string(structures) + " (--structures N, N >= 1)");
  std::error_code ec;
  if (!fs::exists(dir)) {
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot make the key folder " + dir + ": " + ec.message());
    fs::permissions(dir, fs::perms::owner_all, ec);
  }
  std::vector<std::string> names{"coordinator", fluid_key_name()};
  for (int k = 0; k < structures; ++k)
    names.push_back(structure_key_name(k));
  // Every file is checked before any is written: a refusal leaves the folder as it was.
  for (const std::string& who : names)
    for (const char* ext : {".key", ".pub"}) {
      const std::string path = (fs::path(dir) / who).string() + ext;
      if (!overwrite && fs::exists(fs::symlink_status(path)))
        throw std::invalid_argument(path +
                                    " exists; keep the run's keys, or pass --force to "
                                    "replace them (every peer then needs the new ones)");
    }
  std::vector<std::string> written;
  for (const std::string& who : names) {
    const CurveKeyPair k = generate_curve_keys();
    const std::string base = (fs::path(dir) / who).string();
    write_file(base + ".key", key_text(k, true, who.c_str()), 0600, overwrite);
    write_file(base + ".pub", key_text(k, false, who.c_str()), 0644, overwrite);
    written.push_back(base + ".key");
    written.push_back(base + ".pub");
  }
  return written;
}

CurveKeyPair read_key_file(const std::string& path, bool need_secret) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw std::invalid_argument(
        "cannot read the key file " + path + ": " + std::strerror(errno) +
        " (make the run's keys with thinfsi-keys DIR --structures N, N the case's "
        "structures)");
  if (need_secret && (st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::invalid_argument("the key file " + path + " holds a secret key but has mode " +
                                mode + ": others may read it; chmod 600 " + path);
  }
  std::ifstream in(path);
  CurveKeyPair k;
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    const std::string key = eq == std::string::npos ? line : trim(line.substr(0, eq));
    const std::string value = eq == std::string::npos ? "" : trim(line.substr(eq + 1));
    if (key == "public-key") {
      k.public_key = value;
    } else if (key == "secret-key") {
      k.secret_key = value;
    } else {
      throw std::invalid_argument("the key file " + path + " has an unknown line '" + line +
                                  "'; it holds 'public-key = ...' and 'secret-key = ...' lines "
                                  "(remake it with thinfsi-keys)");
    }
  }
  if (!valid_z85_key(k.public_key) || (need_secret && !valid_z85_key(k.secret_key)))
    throw std::invalid_argument("the key file " + path + " has no valid " +
                                (need_secret ? "public-key and secret-key" : "public-key") +
                                " (40 Z85 characters each); remake it with thinfsi-keys");
  return k;
}

CurveServerKeys service_keys(const std::string& dir, const std::string& name) {
  const CurveKeyPair own = read_key_file((fs::path(dir) / (name + ".key")).string(), true);
  const CurveKeyPair client = read_key_file((fs::path(dir) / "coordinator.pub").string(), false);
  return {own, {client.public_key}};
}

CurveClientKeys coordinator_keys(const std::string& dir, const std::string& name) {
  const CurveKeyPair own = read_key_file((fs::path(dir) / "coordinator.key").string(), true);
  const std::string file = (fs::path(dir) / (name + ".pub")).string();
  const CurveKeyPair server = read_key_file(file, false);
  return {own, server.public_key, file};
}

// ---- ZAP ----

ZapHandler::ZapHandler(zmq::context_t& context, std::vector<std::string> clients, std::ostream* log,
                       std::string name)
    : socket_(context, zmq::socket_type::rep),
      clients_(std::move(clients)),
      log_(log),
      name_(std::move(name)) {
  socket_.set(zmq::sockopt::linger, 0);
  uninterrupted([&] { socket_.bind("inproc://zeromq.zap.01"); });
}

void ZapHandler::handle_pending() {
  // A request: version, request id, domain, address, routing id, mechanism, credentials...
  for (;;) {
    std::vector<zmq::message_t> frames;
    zmq::message_t frame;
    if (!recv_frame(socket_, frame, zmq::recv_flags::dontwait)) return;
    frames.push_back(std::move(frame));
    while (frames.back().more()) {
      zmq::message_t more;
      if (!recv_frame(socket_, more, zmq::recv_flags::none)) break;
      frames.push_back(std::move(more));
    }
    const std::string version = frames.size() > 0 ? frames[0].to_string() : "";
    const std::string request_id = frames.size() > 1 ? frames[1].to_string() : "";
    const std::string address = frames.size() > 3 ? frames[3].to_string() : "?";
    const std::string mechanism = frames.size() > 5 ? frames[5].to_string() : "";
    std::string client;
    if (mechanism == "CURVE" && frames.size() > 6 && frames[6].size() == 32) {
      char z85[41];
      zmq_z85_encode(z85, static_cast<const std::uint8_t*>(frames[6].data()), 32);
      client = z85;
    }
    bool admitted = false;
    for (const std::string& k : clients_)
      admitted = admitted || (!client.empty() && k == client);
    if (!admitted && log_) {
      *log_ << name_ << ": refused a connection from " << address << ": its CURVE key "
            << (client.empty() ? std::string("is missing") : "'" + client + "'")
            << " is not the run's coordinator key (coordinator.pub in --curve-keys)" << std::endl;
    }
    const char* code = admitted ? "200" : "400";
    const char* text = admitted ? "OK" : "not the run's coordinator key";
    send_frame(socket_, zmq::buffer(version), zmq::send_flags::sndmore);
    send_frame(socket_, zmq::buffer(request_id), zmq::send_flags::sndmore);
    send_frame(socket_, zmq::buffer(std::string_view(code)), zmq::send_flags::sndmore);
    send_frame(socket_, zmq::buffer(std::string_view(text)), zmq::send_flags::sndmore);
    send_frame(socket_, zmq::buffer(std::string_view("")), zmq::send_flags::sndmore);  // user id
    send_frame(socket_, zmq::buffer(std::string_view("")), zmq::send_flags::none);     // metadata
  }
}

}  // namespace thinfsi::coupling
