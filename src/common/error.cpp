// SPDX-License-Identifier: BSD-3-Clause
#include "gvdtg/common/error.hpp"

#include <sstream>

namespace gvdtg {

void requireParam(bool ok, const char* owner, const char* field, double value, const char* expected) {
  if (ok) return;
  std::ostringstream os;
  os.precision(17);
  os << owner << ": " << field << " = " << value << " is invalid; expected " << expected;
  throw InvalidParamsError(os.str());
}

}  // namespace gvdtg
