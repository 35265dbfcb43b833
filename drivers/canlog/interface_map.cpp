#include "drivers/canlog/interface_map.hpp"

#include <cstring>

namespace omnileap::canlog {

namespace {
bool validName(const char* b, size_t n) {
  if (n == 0 || n > kMaxIfName) return false;
  for (size_t k = 0; k < n; ++k)
    if (b[k] <= ' ' || b[k] >= 0x7F || b[k] == '=') return false;
  return true;
}
}  // namespace

const char* InterfaceMap::addErrorMessage(AddError e) {
  switch (e) {
    case AddError::kOk: return "ok";
    case AddError::kSyntax: return "expected <new-interface>=<logged-interface>, e.g. vcan0=can0";
    case AddError::kNameTooLong: return "interface name longer than 16 characters";
    case AddError::kFull: return "more than 20 interface assignments";
    case AddError::kDuplicate: return "logged interface assigned twice";
  }
  return "?";
}

InterfaceMap::AddError InterfaceMap::add(const char* a) {
  const char* eq = std::strchr(a, '=');
  if (!eq) return AddError::kSyntax;
  const size_t nto = size_t(eq - a);
  const size_t nfrom = std::strlen(eq + 1);
  if (nto > kMaxIfName || nfrom > kMaxIfName) return AddError::kNameTooLong;
  if (!validName(a, nto) || !validName(eq + 1, nfrom)) return AddError::kSyntax;
  if (n_ == kCapacity) return AddError::kFull;
  for (size_t k = 0; k < n_; ++k)
    if (std::strcmp(e_[k].from, eq + 1) == 0) return AddError::kDuplicate;
  std::memcpy(e_[n_].to, a, nto);
  e_[n_].to[nto] = '\0';
  std::memcpy(e_[n_].from, eq + 1, nfrom);
  e_[n_].from[nfrom] = '\0';
  ++n_;
  return AddError::kOk;
}

bool InterfaceMap::apply(LogRecord& r) const {
  for (size_t k = 0; k < n_; ++k)
    if (std::strcmp(e_[k].from, r.ifname) == 0) {
      std::memcpy(r.ifname, e_[k].to, sizeof(r.ifname));
      return true;
    }
  return false;
}

}  // namespace omnileap::canlog
