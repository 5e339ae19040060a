# Writes OUT: a C++ source defining `const char* const NAME` with the text of FILE.
file(READ ${FILE} text)
set(body "// Generated from ${FILE}.\nnamespace sedonset {\nextern const char* const ${NAME};\nconst char* const ${NAME} = R\"SEDONSET_TEXT(${text})SEDONSET_TEXT\";\n}  // namespace sedonset\n")
file(WRITE ${OUT}.tmp "${body}")
file(RENAME ${OUT}.tmp ${OUT})
