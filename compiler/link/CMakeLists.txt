# tessera_slc: the SL compiler (frontend: lexer, parser, checker; codegen: GLSL; link: groups,
# the public API of tessera/sl/Shader.h and .tso files).
add_library(tessera_slc STATIC
  ${PROJECT_SOURCE_DIR}/compiler/frontend/Source.cpp
  ${PROJECT_SOURCE_DIR}/compiler/frontend/Lexer.cpp
  ${PROJECT_SOURCE_DIR}/compiler/frontend/Parser.cpp
  ${PROJECT_SOURCE_DIR}/compiler/frontend/Builtins.cpp
  ${PROJECT_SOURCE_DIR}/compiler/frontend/Sema.cpp
  ${PROJECT_SOURCE_DIR}/compiler/codegen/Prelude.cpp
  ${PROJECT_SOURCE_DIR}/compiler/codegen/Codegen.cpp
  ${PROJECT_SOURCE_DIR}/compiler/codegen/Queries.cpp
  Link.cpp
  Opacity.cpp
  Fold.cpp)
target_include_directories(tessera_slc PUBLIC ${PROJECT_SOURCE_DIR}/compiler/include ${PROJECT_SOURCE_DIR})
target_link_libraries(tessera_slc PUBLIC tessera_spirv tessera_kernels tessera_slpp)
