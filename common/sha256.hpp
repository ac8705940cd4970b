#pragma once
/// @file
/// SHA-256 of a byte string (OpenSSL EVP), for the scenario hash in summary.json.

#include <string>

namespace auvform {

/// Lower-case hex SHA-256 digest of `bytes` (64 characters).
std::string Sha256Hex(const std::string& bytes);

}  // namespace auvform
