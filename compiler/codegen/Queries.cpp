#include "compiler/codegen/Queries.h"

#include <tuple>

namespace tessera::sl {

const char* toString(QueryFunction f) {
  switch (f) {
    case QueryFunction::Attribute:
      return "attribute";
    case QueryFunction::Option:
      return "option";
    case QueryFunction::RendererInfo:
      return "rendererinfo";
    case QueryFunction::TextureInfo:
      return "textureinfo";
  }
  return "?";
}

namespace {
uint32_t wordsOf(BaseType t) {
  switch (t) {
    case BaseType::Matrix:
      return 16;
    case BaseType::Point:
    case BaseType::Vector:
    case BaseType::Normal:
    case BaseType::Color:
      return 3;
    default:
      return 1;
  }
}
std::string u32(uint32_t v) {
  return std::to_string(v) + "u";
}
}  // namespace

const HostQuery& QueryCollector::add(HostQuery q) {
  auto key = [](const HostQuery& h) {
    return std::make_tuple(int(h.function), h.name, int(h.nameShader), h.nameParam, h.dataName,
                           int(h.type), h.arraySize);
  };
  for (const HostQuery& h : table_.queries)
    if (key(h) == key(q)) return h;
  q.words = wordsOf(q.type) * uint32_t(q.arraySize > 0 ? q.arraySize : 1);
  q.offset = table_.blockWords;
  table_.blockWords += 1 + q.words;
  table_.queries.push_back(q);
  return table_.queries.back();
}

bool queryType(const Type& t, BaseType* base, int* arraySize) {
  if (t.arraySize < 0) return false;
  *arraySize = t.arraySize;
  switch (t.kind) {
    case TypeKind::Float:
      *base = BaseType::Float;
      return true;
    case TypeKind::Point:
      *base = BaseType::Point;
      return true;
    case TypeKind::Vector:
      *base = BaseType::Vector;
      return true;
    case TypeKind::Normal:
      *base = BaseType::Normal;
      return true;
    case TypeKind::Color:
      *base = BaseType::Color;
      return true;
    case TypeKind::Matrix:
      *base = BaseType::Matrix;
      return true;
    case TypeKind::String:
      *base = BaseType::String;
      return true;
    default:
      return false;
  }
}

std::string queryReadCode(const HostQuery& q, const Type& outType, const std::string& out) {
  std::string at = "tsl_grid.queries + " + u32(q.offset);
  std::string found = "(tsl_grid.queries != TSL_NONE && tsl_pw(" + at + ") != 0u)";
  uint32_t per = wordsOf(q.type);
  int n = outType.arraySize > 0 ? outType.arraySize : 1;
  std::string copy;
  for (int e = 0; e < n; ++e) {
    std::string lhs = outType.arraySize > 0 ? out + "[" + std::to_string(e) + "]" : out;
    std::string w = at + " + " + u32(1 + uint32_t(e) * per);
    std::string v;
    switch (q.type) {
      case BaseType::Float:
        v = "tsl_pf(" + w + ")";
        break;
      case BaseType::String:
        v = "tsl_pw(" + w + ")";
        break;
      case BaseType::Matrix:
        v = "tsl_pm(" + w + ")";
        break;
      default:
        v = "tsl_pv(" + w + ")";
        break;
    }
    copy += lhs + " = " + v + ", ";
  }
  return "(" + found + " ? (" + copy + "1.0) : 0.0)";
}

bool queryFunctionOf(const std::string& n, QueryFunction* f) {
  if (n == "attribute")
    *f = QueryFunction::Attribute;
  else if (n == "option")
    *f = QueryFunction::Option;
  else if (n == "rendererinfo")
    *f = QueryFunction::RendererInfo;
  else if (n == "textureinfo")
    *f = QueryFunction::TextureInfo;
  else
    return false;
  return true;
}

}  // namespace tessera::sl
