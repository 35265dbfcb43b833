// canplayer-style interface assignments "<new>=<logged>" (e.g. vcan0=can0):
// a record logged on <logged> is renamed to <new>. Fixed capacity (20, as
// canplayer), heap-free.
#pragma once

#include <cstddef>

#include "drivers/canlog/candump_line.hpp"

namespace omnileap::canlog {

class InterfaceMap {
 public:
  static constexpr size_t kCapacity = 20;

  enum class AddError { kOk = 0, kSyntax, kNameTooLong, kFull, kDuplicate };
  // Adds "new=old" (text without spaces). kDuplicate if `old` is already mapped.
  AddError add(const char* assignment);
  static const char* addErrorMessage(AddError e);

  size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }

  // Renames r if its interface is mapped; returns whether it was.
  bool apply(LogRecord& r) const;

 private:
  struct Entry {
    char to[kMaxIfName + 1];
    char from[kMaxIfName + 1];
  };
  Entry e_[kCapacity] = {};
  size_t n_ = 0;
};

}  // namespace omnileap::canlog
