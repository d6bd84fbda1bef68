#include "compiler/link/Opacity.h"

namespace tessera::sl {
namespace {

bool isGlobal(const Expr* e, const char* name) {
  return e && e->kind == ExprKind::Ident && e->text == name &&
         (!e->var || e->var->role == VarRole::Global);
}

// False when the expression tree may write Oi with something other than Os.
bool exprKeepsOs(const Expr* e) {
  if (!e) return true;
  switch (e->kind) {
    case ExprKind::Assign:
      if (isGlobal(e->args[0].get(), "Oi") && !(e->text == "=" && isGlobal(e->args[1].get(), "Os")))
        return false;
      break;
    case ExprKind::IncDec:
      if (isGlobal(e->args[0].get(), "Oi")) return false;
      break;
    case ExprKind::Call:
      for (const ExprP& a : e->args)
        if (isGlobal(a.get(), "Oi") && (e->func || e->text.rfind("set", 0) == 0)) return false;
      break;
    default:
      break;
  }
  for (const ExprP& a : e->args)
    if (!exprKeepsOs(a.get())) return false;
  return true;
}

bool stmtKeepsOs(const Stmt* s) {
  if (!s) return true;
  for (const ExprP& e : s->exprs)
    if (!exprKeepsOs(e.get())) return false;
  for (const StmtP& b : s->body)
    if (!stmtKeepsOs(b.get())) return false;
  if (!stmtKeepsOs(s->init.get())) return false;
  for (const VarDecl* v : s->decls) {
    if (!exprKeepsOs(v->init.get())) return false;
    for (const ExprP& e : v->arrayInit)
      if (!exprKeepsOs(e.get())) return false;
  }
  return true;
}

}  // namespace

bool opacityIsOs(const Module& module) {
  for (const auto& f : module.funcs) {
    if (!stmtKeepsOs(f->body.get())) return false;
    for (const VarDecl* v : f->formals)
      if (!exprKeepsOs(v->init.get())) return false;
  }
  return true;
}

}  // namespace tessera::sl
