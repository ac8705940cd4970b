#pragma once
/// @file
/// Version of this build: the project version and, when built from a git checkout, the
/// revision ("0.1.0+g0dcc36f", "-dirty" if the tree had local changes at build time).

namespace auvform {

const char* AuvformVersion();

}  // namespace auvform
