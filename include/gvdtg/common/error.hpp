// SPDX-License-Identifier: BSD-3-Clause
// The project-wide exception hierarchy. Bad input or misuse throws; expected outcomes
// (no path, no frontier) are returned as status values instead.
#pragma once

#include <stdexcept>
#include <string>

namespace gvdtg {

/// Base of every exception gvdtg throws. Messages name the function, file, field or value at fault.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A cell or point outside the grid was accessed through a checked accessor.
class OutOfBoundsError : public Error {
 public:
  using Error::Error;
};

/// A map file or map value is malformed (missing key, bad resolution, truncated image, ...).
class InvalidMapError : public Error {
 public:
  using Error::Error;
};

/// A parameter is out of its valid range, of the wrong type, or unknown.
class InvalidParamsError : public Error {
 public:
  using Error::Error;
};

/// Throws InvalidParamsError "<owner>: <field> = <value> is invalid; expected <expected>" unless `ok`.
void requireParam(bool ok, const char* owner, const char* field, double value, const char* expected);

/// A file could not be read or written.
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace gvdtg
