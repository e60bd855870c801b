# Writes a C++ source holding the text of a scene file, so the binary needs no file at run
# time. Invoked as: cmake -DINPUT=... -DOUTPUT=... -DSYMBOL=... -P embed_scene.cmake
file(READ "${INPUT}" text)
file(WRITE "${OUTPUT}.tmp"
  "// Generated from ${INPUT} by embed_scene.cmake; do not edit.\n"
  "#include \"app/default_scene.h\"\n"
  "namespace rt {\n"
  "const char* const ${SYMBOL} = R\"rayterm_scene(${text})rayterm_scene\";\n"
  "}  // namespace rt\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
