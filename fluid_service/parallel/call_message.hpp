// A call of rank 0 to the other fluid ranks and its arguments, as the bytes of one broadcast
// (ranks.cpp). Each collective costs a step its latency, about alpha log2 N on N ranks, so a call
// goes out as one message of kHeadBytes rather than as the call and then the arguments one by one
// (two broadcasts a vector: its size, its values); arguments that do not fit follow in a second
// broadcast. Rank 0 puts them, the followers get them in the same order. No MPI here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace thinfsi::fluid_parallel {

class CallMessage {
 public:
  // The bytes every rank takes in the first broadcast: the call, the size, and the arguments of
  // the coupled step's calls, the largest SET_INTERFACE with its pressure query, for a rod of up
  // to about 110 points (4 numbers each) and as many quadrature points (5 each).
  static constexpr std::size_t kHeadBytes = 8192;

  explicit CallMessage(int call);  // to send: the call, no arguments yet
  CallMessage();                   // to receive into: head() then, if needed, rest()

  void put(double x);
  void put(std::int64_t x);
  void put(const std::vector<double>& v);
  void put(const std::string& s);

  // The call, and each argument in the order it was put. Throws std::logic_error when the
  // message holds no such argument there (the ranks disagree on a call's arguments).
  int call() const;
  // Whether every rank first undoes the last step (its ADVANCE was refused on some rank) before
  // the call: rank 0 sets it before sending, the others read it.
  void set_undo_first();
  bool undo_first() const;
  double get_double();
  std::int64_t get_int64();
  std::vector<double> get_doubles();
  std::string get_string();

  // The first broadcast's kHeadBytes (to fill, or as sent), and after it the rest: empty when
  // the arguments fit in the head, else the bytes beyond it (sized from the head's total).
  char* head();
  std::size_t rest_size() const;
  char* rest();

 private:
  void put_bytes(const void* p, std::size_t n);
  void expect(std::uint64_t n, const char* what) const;  // n more bytes are there, or throws
  void get_bytes(void* p, std::size_t n, const char* what);
  std::vector<char> bytes_;  // [call int32, flags int32, total uint64, arguments...]
  std::size_t read_ = 0;
  bool sending_ = false, sealed_ = false;  // sealed: head() fixed the total
};

}  // namespace thinfsi::fluid_parallel
