// The translation unit that builds the project's precompiled headers (CMakeLists.txt,
// AUVFORM_PCH): the third-party and standard headers nearly every target parses, with and
// without nlohmann-json. A target that links their libraries reuses one (REUSE_FROM), so they
// are parsed once per build tree.
