// Shared pieces of the CanBus base class.
#include "drivers/can/can_bus.hpp"

#include <cstdarg>
#include <cstdio>

namespace omnileap::can {

void CanBus::setError(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(last_error_, sizeof(last_error_), fmt, ap);
  va_end(ap);
}

}  // namespace omnileap::can
