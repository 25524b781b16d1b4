#pragma once
/// \file Error.h
/// Exception types used across VirEn logic. Readers, algorithms and commands throw these; the GUI
/// and the CLI catch them at their boundary and show the message.

#include <stdexcept>
#include <string>

namespace viren {

/// A user-facing error: the message says what went wrong in words a radiologist understands.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input that cannot be read: unknown format, truncated, corrupt or absurd header.
class IoError : public Error {
 public:
  using Error::Error;
};

/// Thrown by long work when the user pressed cancel.
class Canceled : public Error {
 public:
  Canceled() : Error("canceled by the user") {}
};

}  // namespace viren
