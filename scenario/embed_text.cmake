# cmake -DINPUT=file -DOUTPUT=file.cpp -DSYMBOL=name -P embed_text.cmake
# Writes a C++ file defining `const char auvform::SYMBOL[]` with the bytes of INPUT as a
# raw string literal (rewritten only when the content changes).
file(READ "${INPUT}" text)
string(FIND "${text}" ")AUVFORM_EMBED\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )AUVFORM_EMBED\"")
endif()
set(content "// Generated from ${INPUT} by scenario/embed_text.cmake; do not edit.
namespace auvform {
extern const char ${SYMBOL}[];
const char ${SYMBOL}[] = R\"AUVFORM_EMBED(${text})AUVFORM_EMBED\";
}  // namespace auvform
")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL content)
  file(WRITE "${OUTPUT}" "${content}")
endif()
