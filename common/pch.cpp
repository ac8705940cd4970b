// The translation unit that builds the project's precompiled header (CMakeLists.txt,
// AUVFORM_PCH): the third-party and standard headers nearly every target parses. Every
// project target reuses it (REUSE_FROM), so they are parsed once per build tree.
