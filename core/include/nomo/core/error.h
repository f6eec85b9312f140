#pragma once
// Error values for bad input from outside (wire, files, command line). The message names the place,
// e.g. "config/walk/type0.toml:12:3: unknown key \"omega\"".

#include <string>
#include <utility>
#include <variant>

#include "nomo/core/check.h"

namespace nomo {

struct Error {
  std::string message;
};

// A value or an Error. Reading the value of an error (or the error of a value) is a bug in the caller
// and aborts.
template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Error error) : storage_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(storage_); }
  explicit operator bool() const { return ok(); }

  const T& value() const& {
    NOMO_CHECK(ok());
    return std::get<T>(storage_);
  }
  T& value() & {
    NOMO_CHECK(ok());
    return std::get<T>(storage_);
  }
  T&& value() && {
    NOMO_CHECK(ok());
    return std::get<T>(std::move(storage_));
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const {
    NOMO_CHECK(!ok());
    return std::get<Error>(storage_);
  }

 private:
  std::variant<T, Error> storage_;
};

// For operations that produce nothing but may fail.
struct Ok {};
using Status = Result<Ok>;

}  // namespace nomo
