// Host queries of a shading group: attribute(), option(), rendererinfo() and textureinfo()
// are answered on the host (their names are strings, which never reach the GPU as text), so
// code generation turns each call into a read of the grid's query block (shading_abi.h,
// TslGrid.queries) and collects the distinct queries for the runtime (tessera/sl/Shader.h,
// GroupQueries).
#pragma once

#include <string>

#include "compiler/frontend/Ast.h"
#include "tessera/sl/Shader.h"

namespace tessera::sl {

class QueryCollector {
 public:
  // The slot of `q` (its offset and words filled in): an identical earlier query shares it.
  const HostQuery& add(HostQuery q);
  const GroupQueries& queries() const { return table_; }

 private:
  GroupQueries table_;
};

// The SL type of an output variable as a query type; false for types a query cannot fill
// (void, indeterminate arrays).
bool queryType(const Type& t, BaseType* base, int* arraySize);

// GLSL expression of one call: 1.0 after copying the slot's value into `out` (an lvalue of
// type `outType`) when the host found it, else 0.0 with `out` untouched.
std::string queryReadCode(const HostQuery& q, const Type& outType, const std::string& out);

// The function a built-in name stands for; false when it is not a host query.
bool queryFunctionOf(const std::string& builtin, QueryFunction* f);

}  // namespace tessera::sl
