#include "pddl/parser.h"

#include <algorithm>
#include <cctype>
#include <functional>
#include <sstream>

#include "common/error.h"

namespace declutter::pddl {
namespace {

// ---------------------------------------------------------------------------------------------
// S-expressions with positions.

struct SExpr {
  bool is_list = false;
  std::string atom;  // lower case
  std::vector<SExpr> items;
  SourceLoc loc;
};

[[noreturn]] void FailAt(const std::string& file, SourceLoc loc, const std::string& message) {
  std::ostringstream os;
  os << file << ":" << loc.line << ":" << loc.column << ": " << message;
  throw BadInput(os.str());
}

SExpr ReadSExpr(const std::string& text, const std::string& file) {
  std::vector<SExpr> stack;
  stack.emplace_back();
  stack.back().is_list = true;
  int line = 1, col = 1;
  bool seen_top = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    const SourceLoc here{line, col};
    if (c == '\n') {
      ++line;
      col = 1;
      ++i;
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++col;
      ++i;
      continue;
    }
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    if (c == '(') {
      if (stack.size() == 1 && seen_top) FailAt(file, here, "expected end of file after the closing ')' of the definition");
      SExpr list;
      list.is_list = true;
      list.loc = here;
      stack.push_back(std::move(list));
      ++col;
      ++i;
      continue;
    }
    if (c == ')') {
      if (stack.size() == 1) FailAt(file, here, "unexpected ')' (no matching '(')");
      SExpr done = std::move(stack.back());
      stack.pop_back();
      stack.back().items.push_back(std::move(done));
      if (stack.size() == 1) seen_top = true;
      ++col;
      ++i;
      continue;
    }
    SExpr a;
    a.loc = here;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '(' && text[i] != ')' &&
           text[i] != ';') {
      a.atom.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(text[i]))));
      ++i;
      ++col;
    }
    if (stack.size() == 1) FailAt(file, here, "expected '(' to start the definition, got '" + a.atom + "'");
    stack.back().items.push_back(std::move(a));
  }
  if (stack.size() > 1) FailAt(file, stack.back().loc, "'(' is never closed (end of file reached)");
  if (stack[0].items.empty()) FailAt(file, SourceLoc{line, col}, "expected '(define ...)', got end of file");
  return std::move(stack[0].items[0]);
}

std::string Describe(const SExpr& e) {
  if (!e.is_list) return "'" + e.atom + "'";
  if (e.items.empty()) return "'()'";
  if (!e.items[0].is_list) return "'(" + e.items[0].atom + " ...'";
  return "a list";
}

bool IsKeyword(const SExpr& e, const char* kw) { return !e.is_list && e.atom == kw; }

// ---------------------------------------------------------------------------------------------
// Shared parsing context.

struct Scope {
  std::vector<PddlVariable> vars;  // innermost last
  int next_slot = 0;
  int max_slots = 0;
};

class Parser {
 public:
  Parser(const std::string& file, PddlDomain* domain, const std::vector<std::pair<std::string, int>>* objects)
      : file_(file), domain_(domain), objects_(objects) {}

  [[noreturn]] void Fail(SourceLoc loc, const std::string& m) const { FailAt(file_, loc, m); }

  const SExpr& ExpectList(const SExpr& e, const std::string& what) const {
    if (!e.is_list) Fail(e.loc, "expected " + what + ", got " + Describe(e));
    return e;
  }
  const std::string& ExpectName(const SExpr& e, const std::string& what) const {
    if (e.is_list) Fail(e.loc, "expected " + what + ", got a list");
    return e.atom;
  }

  /// `a b - t c` -> (name, type, loc); untyped names are of type object.
  struct TypedEntry {
    std::string name;
    std::string type;
    SourceLoc loc, type_loc;
  };
  std::vector<TypedEntry> TypedList(const SExpr& list, std::size_t begin, bool variables) const {
    std::vector<TypedEntry> out;
    std::size_t pending = 0;  // entries without a type yet
    for (std::size_t i = begin; i < list.items.size(); ++i) {
      const SExpr& e = list.items[i];
      if (e.is_list) Fail(e.loc, std::string("expected ") + (variables ? "a variable '?x'" : "a name") + " or '-', got a list");
      if (e.atom == "-") {
        if (pending == 0) Fail(e.loc, "'-' must follow at least one name");
        if (i + 1 >= list.items.size()) Fail(e.loc, "expected a type name after '-'");
        const SExpr& t = list.items[i + 1];
        if (t.is_list) {
          if (!t.items.empty() && !t.items[0].is_list && t.items[0].atom == "either")
            Fail(t.loc, "'(either ...)' types are not supported");
          Fail(t.loc, "expected a type name after '-', got a list");
        }
        for (std::size_t k = out.size() - pending; k < out.size(); ++k) {
          out[k].type = t.atom;
          out[k].type_loc = t.loc;
        }
        pending = 0;
        ++i;
        continue;
      }
      if (variables && e.atom[0] != '?') Fail(e.loc, "expected a variable '?x', got '" + e.atom + "'");
      if (!variables && e.atom[0] == '?') Fail(e.loc, "expected a name, got the variable '" + e.atom + "'");
      out.push_back({e.atom, "object", e.loc, e.loc});
      ++pending;
    }
    return out;
  }

  int ResolveType(const std::string& name, SourceLoc loc) const {
    const int t = domain_->TypeIndex(name);
    if (t < 0) Fail(loc, "undeclared type '" + name + "'");
    return t;
  }

  std::vector<PddlVariable> DeclareVariables(const SExpr& list, Scope* scope) const {
    std::vector<PddlVariable> vars;
    for (const auto& e : TypedList(list, 0, true)) {
      for (const auto& v : vars)
        if (v.name == e.name) Fail(e.loc, "variable '" + e.name + "' declared twice");
      PddlVariable v{e.name, ResolveType(e.type, e.type_loc), scope->next_slot++};
      scope->max_slots = std::max(scope->max_slots, scope->next_slot);
      vars.push_back(v);
    }
    return vars;
  }

  int TermType(const PddlTerm& t, const Scope& scope) const {
    if (t.object >= 0) return (*objects_)[t.object].second;
    for (const auto& v : scope.vars)
      if (v.slot == t.var) return v.type;
    return 0;
  }

  PddlTerm Term(const SExpr& e, const Scope& scope) const {
    if (e.is_list) Fail(e.loc, "expected a variable or an object name, got a list");
    PddlTerm t;
    t.loc = e.loc;
    if (e.atom[0] == '?') {
      for (auto it = scope.vars.rbegin(); it != scope.vars.rend(); ++it) {
        if (it->name == e.atom) {
          t.var = it->slot;
          return t;
        }
      }
      Fail(e.loc, "undeclared variable '" + e.atom + "'");
    }
    for (std::size_t i = 0; i < objects_->size(); ++i) {
      if ((*objects_)[i].first == e.atom) {
        t.object = static_cast<int>(i);
        return t;
      }
    }
    Fail(e.loc, "undeclared object or constant '" + e.atom + "'");
  }

  void CheckArgs(const PddlSignature& sig, const std::vector<PddlTerm>& args, const Scope& scope, SourceLoc loc,
                 const char* kind) const {
    if (args.size() != sig.arg_types.size()) {
      std::ostringstream os;
      os << "arity mismatch: " << kind << " '" << sig.name << "' takes " << sig.arg_types.size() << " argument(s), got "
         << args.size();
      Fail(loc, os.str());
    }
    for (std::size_t i = 0; i < args.size(); ++i) {
      if (args[i].object < 0) continue;  // variables: their type is checked when bound
      const int t = TermType(args[i], scope);
      if (!domain_->IsSubtype(t, sig.arg_types[i]))
        Fail(args[i].loc, "type mismatch: '" + (*objects_)[args[i].object].first + "' is of type '" + domain_->types[t] +
                              "', argument " + std::to_string(i + 1) + " of '" + sig.name + "' is of type '" +
                              domain_->types[sig.arg_types[i]] + "'");
    }
  }

  PddlAtom Atom(const SExpr& e, const Scope& scope) const {
    if (e.items.empty() || e.items[0].is_list) Fail(e.loc, "expected a predicate name");
    const int p = domain_->PredicateIndex(e.items[0].atom);
    if (p < 0) Fail(e.items[0].loc, "undeclared predicate '" + e.items[0].atom + "'");
    PddlAtom a;
    a.predicate = p;
    for (std::size_t i = 1; i < e.items.size(); ++i) a.args.push_back(Term(e.items[i], scope));
    CheckArgs(domain_->predicates[p], a.args, scope, e.loc, "predicate");
    return a;
  }

  PddlFormula Formula(const SExpr& e, Scope* scope) const {
    ExpectList(e, "a formula '(...)'");
    PddlFormula f;
    f.loc = e.loc;
    if (e.items.empty()) return f;  // () = true
    if (e.items[0].is_list) Fail(e.items[0].loc, "expected a connective or a predicate name, got a list");
    const std::string& head = e.items[0].atom;
    if (head == "and" || head == "or") {
      f.kind = head == "and" ? FormulaKind::kAnd : FormulaKind::kOr;
      for (std::size_t i = 1; i < e.items.size(); ++i) f.children.push_back(Formula(e.items[i], scope));
      return f;
    }
    if (head == "not") {
      if (e.items.size() != 2) Fail(e.loc, "expected '(not FORMULA)' with exactly one formula");
      f.kind = FormulaKind::kNot;
      f.children.push_back(Formula(e.items[1], scope));
      return f;
    }
    if (head == "imply") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(imply FORMULA FORMULA)'");
      f.kind = FormulaKind::kImply;
      f.children.push_back(Formula(e.items[1], scope));
      f.children.push_back(Formula(e.items[2], scope));
      return f;
    }
    if (head == "exists" || head == "forall") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(" + head + " (VARIABLES) FORMULA)'");
      f.kind = head == "exists" ? FormulaKind::kExists : FormulaKind::kForall;
      const int saved_slot = scope->next_slot;
      f.vars = DeclareVariables(ExpectList(e.items[1], "a variable list '(?x - type ...)'"), scope);
      for (const auto& v : f.vars) scope->vars.push_back(v);
      f.children.push_back(Formula(e.items[2], scope));
      scope->vars.resize(scope->vars.size() - f.vars.size());
      scope->next_slot = saved_slot;
      return f;
    }
    if (head == "=") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(= TERM TERM)'");
      f.kind = FormulaKind::kEquals;
      f.atom.args.push_back(Term(e.items[1], *scope));
      f.atom.args.push_back(Term(e.items[2], *scope));
      return f;
    }
    f.kind = FormulaKind::kAtom;
    f.atom = Atom(e, *scope);
    return f;
  }

  PddlCostExpr CostExpr(const SExpr& e, const Scope& scope) const {
    PddlCostExpr c;
    c.loc = e.loc;
    if (!e.is_list) {
      c.constant = Number(e, "a non-negative integer cost");
      return c;
    }
    if (e.items.empty() || e.items[0].is_list) Fail(e.loc, "expected a number or '(function args...)'");
    const int fn = domain_->FunctionIndex(e.items[0].atom);
    if (fn < 0) Fail(e.items[0].loc, "undeclared function '" + e.items[0].atom + "'");
    if (domain_->functions[fn].name == "total-cost") Fail(e.loc, "'total-cost' cannot be a cost term");
    c.function = fn;
    for (std::size_t i = 1; i < e.items.size(); ++i) c.args.push_back(Term(e.items[i], scope));
    CheckArgs(domain_->functions[fn], c.args, scope, e.loc, "function");
    return c;
  }

  int Number(const SExpr& e, const std::string& what) const {
    if (e.is_list) Fail(e.loc, "expected " + what + ", got a list");
    const std::string& s = e.atom;
    std::string digits = s;
    if (digits.size() > 2 && digits.compare(digits.size() - 2, 2, ".0") == 0) digits.resize(digits.size() - 2);
    if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit))
      Fail(e.loc, "expected " + what + ", got '" + s + "'");
    return std::stoi(digits);
  }

  PddlEffect Effect(const SExpr& e, Scope* scope) const {
    ExpectList(e, "an effect '(...)'");
    PddlEffect f;
    f.loc = e.loc;
    if (e.items.empty()) return f;  // () = no effect
    if (e.items[0].is_list) Fail(e.items[0].loc, "expected an effect keyword or a predicate name, got a list");
    const std::string& head = e.items[0].atom;
    if (head == "and") {
      for (std::size_t i = 1; i < e.items.size(); ++i) f.children.push_back(Effect(e.items[i], scope));
      return f;
    }
    if (head == "not") {
      if (e.items.size() != 2) Fail(e.loc, "expected '(not (PREDICATE ARGS))'");
      const SExpr& inner = ExpectList(e.items[1], "an atom '(predicate args...)'");
      f.kind = EffectKind::kDelete;
      f.atom = Atom(inner, *scope);
      return f;
    }
    if (head == "forall") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(forall (VARIABLES) EFFECT)'");
      f.kind = EffectKind::kForall;
      const int saved_slot = scope->next_slot;
      f.vars = DeclareVariables(ExpectList(e.items[1], "a variable list '(?x - type ...)'"), scope);
      for (const auto& v : f.vars) scope->vars.push_back(v);
      f.children.push_back(Effect(e.items[2], scope));
      scope->vars.resize(scope->vars.size() - f.vars.size());
      scope->next_slot = saved_slot;
      return f;
    }
    if (head == "when") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(when CONDITION EFFECT)'");
      f.kind = EffectKind::kWhen;
      f.condition = Formula(e.items[1], scope);
      f.children.push_back(Effect(e.items[2], scope));
      return f;
    }
    if (head == "increase") {
      if (e.items.size() != 3) Fail(e.loc, "expected '(increase (total-cost) COST)'");
      const SExpr& target = e.items[1];
      if (!target.is_list || target.items.size() != 1 || target.items[0].is_list || target.items[0].atom != "total-cost")
        Fail(target.loc, "expected '(total-cost)' (the only numeric fluent supported), got " + Describe(target));
      if (!domain_->has_total_cost) Fail(target.loc, "'total-cost' is not declared in :functions");
      f.kind = EffectKind::kIncrease;
      f.cost = CostExpr(e.items[2], *scope);
      return f;
    }
    if (head == "decrease" || head == "assign" || head == "scale-up" || head == "scale-down")
      Fail(e.loc, "numeric effect '" + head + "' is not supported (only '(increase (total-cost) ...)')");
    f.kind = EffectKind::kAdd;
    f.atom = Atom(e, *scope);
    return f;
  }

 private:
  std::string file_;
  PddlDomain* domain_;
  const std::vector<std::pair<std::string, int>>* objects_;
};

const std::set<std::string>& KnownRequirements() {
  static const std::set<std::string> k = {":strips",
                                          ":typing",
                                          ":negative-preconditions",
                                          ":equality",
                                          ":existential-preconditions",
                                          ":universal-preconditions",
                                          ":quantified-preconditions",
                                          ":conditional-effects",
                                          ":disjunctive-preconditions",
                                          ":action-costs",
                                          ":adl"};
  return k;
}

void CheckHeader(const SExpr& root, const std::string& file, const char* kind, std::string* name) {
  if (!root.is_list || root.items.empty() || !IsKeyword(root.items[0], "define"))
    FailAt(file, root.loc, "expected '(define (" + std::string(kind) + " NAME) ...)'");
  if (root.items.size() < 2 || !root.items[1].is_list || root.items[1].items.size() != 2 ||
      !IsKeyword(root.items[1].items[0], kind) || root.items[1].items[1].is_list)
    FailAt(file, root.items.size() < 2 ? root.loc : root.items[1].loc, "expected '(" + std::string(kind) + " NAME)'");
  *name = root.items[1].items[1].atom;
}

// A domain's :types section: each type's parent (object where none is given; a parent named only as a
// parent is declared with parent object); a type declared twice or a cycle fails.
void ParseTypes(const SExpr& s, Parser* p, PddlDomain* d) {
  const auto entries = p->TypedList(s, 1, false);
  for (const auto& e : entries) {
    if (e.name == "object") continue;
    if (d->TypeIndex(e.name) >= 0) p->Fail(e.loc, "type '" + e.name + "' declared twice");
    d->types.push_back(e.name);
    d->type_parent.push_back(0);
  }
  for (const auto& e : entries) {
    if (e.name == "object") continue;
    int parent = d->TypeIndex(e.type);
    if (parent < 0) {  // a parent type that is only named as a parent
      d->types.push_back(e.type);
      d->type_parent.push_back(0);
      parent = static_cast<int>(d->types.size()) - 1;
    }
    const int t = d->TypeIndex(e.name);
    d->type_parent[t] = parent;
    if (!d->IsSubtype(parent, 0) || d->IsSubtype(parent, t)) p->Fail(e.type_loc, "cyclic type hierarchy at '" + e.type + "'");
  }
}

// A domain's :constants section.
void ParseConstants(const SExpr& s, Parser* p, PddlDomain* d) {
  for (const auto& e : p->TypedList(s, 1, false)) {
    for (const auto& c : d->constants)
      if (c.first == e.name) p->Fail(e.loc, "constant '" + e.name + "' declared twice");
    d->constants.emplace_back(e.name, p->ResolveType(e.type, e.type_loc));
  }
}

// A domain's :predicates (fn false) or :functions (fn true) section: the signatures ("- number" after a
// function is allowed; total-cost takes no arguments and marks the domain as having action costs).
void ParseSignatures(const SExpr& s, bool fn, Parser* p, PddlDomain* d) {
  for (std::size_t k = 1; k < s.items.size(); ++k) {
    const SExpr& e = s.items[k];
    if (fn && !e.is_list && e.atom == "-") {  // "- number" after a function
      if (k + 1 >= s.items.size() || s.items[k + 1].is_list || s.items[k + 1].atom != "number")
        p->Fail(e.loc, "expected '- number' after a function declaration");
      ++k;
      continue;
    }
    p->ExpectList(e, fn ? "a function '(name ?x - type ...)'" : "a predicate '(name ?x - type ...)'");
    if (e.items.empty() || e.items[0].is_list) p->Fail(e.loc, "expected a name");
    PddlSignature sig;
    sig.name = e.items[0].atom;
    sig.loc = e.loc;
    if ((fn ? d->FunctionIndex(sig.name) : d->PredicateIndex(sig.name)) >= 0)
      p->Fail(e.items[0].loc, std::string(fn ? "function" : "predicate") + " '" + sig.name + "' declared twice");
    for (const auto& a : p->TypedList(e, 1, true)) sig.arg_types.push_back(p->ResolveType(a.type, a.type_loc));
    if (fn) {
      if (sig.name == "total-cost") {
        if (!sig.arg_types.empty()) p->Fail(e.loc, "'total-cost' takes no arguments");
        d->has_total_cost = true;
      }
      d->functions.push_back(sig);
    } else {
      d->predicates.push_back(sig);
    }
  }
}

// One ':action' section: its parameters, precondition and effect (required).
void ParseAction(const SExpr& s, Parser* p, PddlDomain* d) {
  if (s.items.size() < 2 || s.items[1].is_list) p->Fail(s.loc, "expected an action name after ':action'");
  PddlAction a;
  a.name = s.items[1].atom;
  a.loc = s.loc;
  if (d->ActionIndex(a.name) >= 0) p->Fail(s.items[1].loc, "action '" + a.name + "' declared twice");
  Scope scope;
  bool have_effect = false;
  for (std::size_t k = 2; k < s.items.size(); k += 2) {
    const std::string& key = p->ExpectName(s.items[k], "':parameters', ':precondition' or ':effect'");
    if (k + 1 >= s.items.size()) p->Fail(s.items[k].loc, "expected a value after '" + key + "'");
    const SExpr& value = s.items[k + 1];
    if (key == ":parameters") {
      a.params = p->DeclareVariables(p->ExpectList(value, "a parameter list '(?x - type ...)'"), &scope);
      scope.vars = a.params;
    } else if (key == ":precondition") {
      a.precondition = p->Formula(value, &scope);
    } else if (key == ":effect") {
      a.effect = p->Effect(value, &scope);
      have_effect = true;
    } else {
      p->Fail(s.items[k].loc, "expected ':parameters', ':precondition' or ':effect', got '" + key + "'");
    }
  }
  if (!have_effect) p->Fail(s.loc, "action '" + a.name + "' has no ':effect'");
  a.num_slots = scope.max_slots;
  d->actions.push_back(std::move(a));
}

}  // namespace

int PddlDomain::TypeIndex(const std::string& n) const {
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i] == n) return static_cast<int>(i);
  return -1;
}
int PddlDomain::PredicateIndex(const std::string& n) const {
  for (std::size_t i = 0; i < predicates.size(); ++i)
    if (predicates[i].name == n) return static_cast<int>(i);
  return -1;
}
int PddlDomain::FunctionIndex(const std::string& n) const {
  for (std::size_t i = 0; i < functions.size(); ++i)
    if (functions[i].name == n) return static_cast<int>(i);
  return -1;
}
int PddlDomain::ActionIndex(const std::string& n) const {
  for (std::size_t i = 0; i < actions.size(); ++i)
    if (actions[i].name == n) return static_cast<int>(i);
  return -1;
}
bool PddlDomain::IsSubtype(int t, int super) const {
  for (int k = 0; t >= 0 && k <= static_cast<int>(types.size()); ++k) {
    if (t == super) return true;
    t = type_parent[t];
  }
  return false;
}
int PddlProblem::ObjectIndex(const std::string& n) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].first == n) return static_cast<int>(i);
  return -1;
}

PddlDomain ParseDomain(const std::string& text, const std::string& file) {
  const SExpr root = ReadSExpr(text, file);
  PddlDomain d;
  d.file = file;
  CheckHeader(root, file, "domain", &d.name);
  d.types = {"object"};
  d.type_parent = {-1};
  Parser p(file, &d, &d.constants);
  // Sections may come in the usual order; types must precede their uses, so parse in two passes:
  // first :requirements :types :constants :predicates :functions, then the actions.
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t i = 2; i < root.items.size(); ++i) {
      const SExpr& s = p.ExpectList(root.items[i], "a section '(:keyword ...)'");
      if (s.items.empty() || s.items[0].is_list) p.Fail(s.loc, "expected a section keyword such as ':predicates'");
      const std::string& kw = s.items[0].atom;
      const bool is_action = kw == ":action";
      if (pass == 0 && is_action) continue;
      if (pass == 1 && !is_action) continue;
      if (kw == ":requirements") {
        for (std::size_t k = 1; k < s.items.size(); ++k) {
          const std::string& r = p.ExpectName(s.items[k], "a requirement such as ':typing'");
          if (!KnownRequirements().count(r)) p.Fail(s.items[k].loc, "unsupported requirement '" + r + "'");
          d.requirements.insert(r);
        }
      } else if (kw == ":types") {
        ParseTypes(s, &p, &d);
      } else if (kw == ":constants") {
        ParseConstants(s, &p, &d);
      } else if (kw == ":predicates" || kw == ":functions") {
        ParseSignatures(s, kw == ":functions", &p, &d);
      } else if (kw == ":action") {
        ParseAction(s, &p, &d);
      } else {
        p.Fail(s.items[0].loc, "unsupported or unknown domain section '" + kw + "'");
      }
    }
  }
  return d;
}

PddlProblem ParseProblem(const std::string& text, const std::string& file, const PddlDomain& domain_in) {
  const SExpr root = ReadSExpr(text, file);
  PddlProblem pr;
  pr.file = file;
  CheckHeader(root, file, "problem", &pr.name);
  pr.objects = domain_in.constants;
  PddlDomain domain = domain_in;  // the parser needs a mutable pointer; it does not modify it
  Parser p(file, &domain, &pr.objects);
  bool have_domain = false, have_goal = false;
  std::vector<const SExpr*> init_sections, goal_sections;
  for (std::size_t i = 2; i < root.items.size(); ++i) {
    const SExpr& s = p.ExpectList(root.items[i], "a section '(:keyword ...)'");
    if (s.items.empty() || s.items[0].is_list) p.Fail(s.loc, "expected a section keyword such as ':init'");
    const std::string& kw = s.items[0].atom;
    if (kw == ":domain") {
      if (s.items.size() != 2 || s.items[1].is_list) p.Fail(s.loc, "expected '(:domain NAME)'");
      pr.domain_name = s.items[1].atom;
      if (pr.domain_name != domain.name)
        p.Fail(s.items[1].loc, "problem is for domain '" + pr.domain_name + "', but the domain is '" + domain.name + "'");
      have_domain = true;
    } else if (kw == ":objects") {
      for (const auto& e : p.TypedList(s, 1, false)) {
        const int existing = pr.ObjectIndex(e.name);
        const int type = p.ResolveType(e.type, e.type_loc);
        if (existing >= 0) {
          if (existing < static_cast<int>(domain.constants.size()) && pr.objects[existing].second == type) continue;
          p.Fail(e.loc, "object '" + e.name + "' declared twice");
        }
        pr.objects.emplace_back(e.name, type);
      }
    } else if (kw == ":init") {
      init_sections.push_back(&s);
    } else if (kw == ":goal") {
      goal_sections.push_back(&s);
      have_goal = true;
    } else if (kw == ":metric") {
      if (s.items.size() != 3 || !IsKeyword(s.items[1], "minimize") || !s.items[2].is_list || s.items[2].items.size() != 1 ||
          !IsKeyword(s.items[2].items[0], "total-cost"))
        p.Fail(s.loc, "expected '(:metric minimize (total-cost))' (the only metric supported)");
      if (!domain.has_total_cost) p.Fail(s.items[2].loc, "'total-cost' is not declared in the domain's :functions");
      pr.minimize_total_cost = true;
    } else if (kw == ":requirements") {
      continue;
    } else {
      p.Fail(s.items[0].loc, "unsupported or unknown problem section '" + kw + "'");
    }
  }
  if (!have_domain) p.Fail(root.loc, "problem has no '(:domain NAME)'");
  if (!have_goal) p.Fail(root.loc, "problem has no '(:goal ...)'");
  Scope empty;
  for (const SExpr* s : init_sections) {
    for (std::size_t k = 1; k < s->items.size(); ++k) {
      const SExpr& e = p.ExpectList(s->items[k], "a fact '(predicate objects...)' or '(= (function objects...) N)'");
      if (!e.items.empty() && IsKeyword(e.items[0], "=")) {
        if (e.items.size() != 3 || !e.items[1].is_list || e.items[1].items.empty() || e.items[1].items[0].is_list)
          p.Fail(e.loc, "expected '(= (function objects...) N)'");
        const SExpr& fe = e.items[1];
        const int fn = domain.FunctionIndex(fe.items[0].atom);
        if (fn < 0) p.Fail(fe.items[0].loc, "undeclared function '" + fe.items[0].atom + "'");
        std::vector<PddlTerm> args;
        for (std::size_t a = 1; a < fe.items.size(); ++a) args.push_back(p.Term(fe.items[a], empty));
        p.CheckArgs(domain.functions[fn], args, empty, fe.loc, "function");
        const int value = p.Number(e.items[2], "a non-negative integer value");
        if (domain.functions[fn].name == "total-cost") {
          if (value != 0) p.Fail(e.items[2].loc, "the initial total-cost must be 0");
          continue;
        }
        std::vector<int> objs;
        for (const auto& t : args) objs.push_back(t.object);
        if (!pr.function_values.emplace(std::make_pair(fn, objs), value).second)
          p.Fail(e.loc, "function value given twice");
        continue;
      }
      if (!e.items.empty() && IsKeyword(e.items[0], "not")) p.Fail(e.loc, "negative facts are not allowed in :init");
      const PddlAtom a = p.Atom(e, empty);
      PddlGroundAtom g;
      g.predicate = a.predicate;
      for (const auto& t : a.args) g.args.push_back(t.object);
      pr.init.push_back(g);
    }
  }
  std::sort(pr.init.begin(), pr.init.end());
  pr.init.erase(std::unique(pr.init.begin(), pr.init.end()), pr.init.end());
  for (const SExpr* s : goal_sections) {
    if (s->items.size() != 2) p.Fail(s->loc, "expected '(:goal FORMULA)'");
    Scope scope;
    pr.goal = p.Formula(s->items[1], &scope);
    pr.goal_num_slots = scope.max_slots;
  }
  return pr;
}

std::string AtomText(const PddlDomain& domain, const PddlProblem& problem, int predicate, const std::vector<int>& args) {
  std::string s = "(" + domain.predicates[predicate].name;
  for (int a : args) s += " " + problem.objects[a].first;
  return s + ")";
}

// ---------------------------------------------------------------------------------------------
// The expanded encoding.

namespace {

class ExpandedWriter {
 public:
  ExpandedWriter(const PddlDomain& d, const PddlProblem& p) : d_(d), p_(p) {}

  std::string Term(const PddlTerm& t, const std::vector<int>& binding, const std::vector<std::string>& names) const {
    if (t.object >= 0) return p_.objects[t.object].first;
    if (binding[t.var] >= 0) return p_.objects[binding[t.var]].first;
    return names[t.var];
  }
  std::string Atom(const PddlAtom& a, const std::vector<int>& b, const std::vector<std::string>& n) const {
    std::string s = "(" + d_.predicates[a.predicate].name;
    for (const auto& t : a.args) s += " " + Term(t, b, n);
    return s + ")";
  }
  std::vector<int> ObjectsOf(int type) const {
    std::vector<int> out;
    for (std::size_t i = 0; i < p_.objects.size(); ++i)
      if (d_.IsSubtype(p_.objects[i].second, type)) out.push_back(static_cast<int>(i));
    return out;
  }
  /// Calls `f` for every assignment of `vars` (written into `b`).
  void ForEach(const std::vector<PddlVariable>& vars, std::size_t k, std::vector<int>* b, const std::function<void()>& f) const {
    if (k == vars.size()) {
      f();
      return;
    }
    for (int o : ObjectsOf(vars[k].type)) {
      (*b)[vars[k].slot] = o;
      ForEach(vars, k + 1, b, f);
    }
    (*b)[vars[k].slot] = -1;
  }
  std::string Formula(const PddlFormula& f, std::vector<int>* b, const std::vector<std::string>& n) const {
    switch (f.kind) {
      case FormulaKind::kTrue: return "(and)";
      case FormulaKind::kAtom: return Atom(f.atom, *b, n);
      case FormulaKind::kEquals: return "(= " + Term(f.atom.args[0], *b, n) + " " + Term(f.atom.args[1], *b, n) + ")";
      case FormulaKind::kNot: return "(not " + Formula(f.children[0], b, n) + ")";
      case FormulaKind::kImply:
        return "(or (not " + Formula(f.children[0], b, n) + ") " + Formula(f.children[1], b, n) + ")";
      case FormulaKind::kAnd:
      case FormulaKind::kOr: {
        std::string s = f.kind == FormulaKind::kAnd ? "(and" : "(or";
        for (const auto& c : f.children) s += " " + Formula(c, b, n);
        return s + ")";
      }
      case FormulaKind::kExists:
      case FormulaKind::kForall: {
        std::string s = f.kind == FormulaKind::kForall ? "(and" : "(or";
        ForEach(f.vars, 0, b, [&] { s += " " + Formula(f.children[0], b, n); });
        return s + ")";
      }
    }
    return "(and)";
  }
  std::string Effect(const PddlEffect& e, std::vector<int>* b, const std::vector<std::string>& n) const {
    switch (e.kind) {
      case EffectKind::kAnd: {
        std::string s = "(and";
        for (const auto& c : e.children) s += " " + Effect(c, b, n);
        return s + ")";
      }
      case EffectKind::kAdd: return Atom(e.atom, *b, n);
      case EffectKind::kDelete: return "(not " + Atom(e.atom, *b, n) + ")";
      case EffectKind::kForall: {
        std::string s = "(and";
        ForEach(e.vars, 0, b, [&] { s += " " + Effect(e.children[0], b, n); });
        return s + ")";
      }
      case EffectKind::kWhen: {
        // (when p (not p)) is the plain delete (not p): this keeps the encoding free of conditional
        // effects, which Fast Downward's LM-cut does not support.
        const PddlEffect& c = e.children[0];
        if (e.condition.kind == FormulaKind::kAtom && c.kind == EffectKind::kDelete &&
            Atom(e.condition.atom, *b, n) == Atom(c.atom, *b, n))
          return "(not " + Atom(c.atom, *b, n) + ")";
        return "(when " + Formula(e.condition, b, n) + " " + Effect(c, b, n) + ")";
      }
      case EffectKind::kIncrease: {
        if (e.cost.function < 0) return "(increase (total-cost) " + std::to_string(e.cost.constant) + ")";
        std::string s = "(increase (total-cost) (" + d_.functions[e.cost.function].name;
        for (const auto& t : e.cost.args) s += " " + Term(t, *b, n);
        return s + "))";
      }
    }
    return "(and)";
  }

 private:
  const PddlDomain& d_;
  const PddlProblem& p_;
};

std::string TypeDecls(const PddlDomain& d) {
  std::string s;
  for (std::size_t t = 1; t < d.types.size(); ++t) s += " " + d.types[t] + " - " + d.types[d.type_parent[t]];
  return s;
}

std::string Signature(const PddlDomain& d, const PddlSignature& sig) {
  std::string s = "(" + sig.name;
  for (std::size_t i = 0; i < sig.arg_types.size(); ++i) s += " ?a" + std::to_string(i) + " - " + d.types[sig.arg_types[i]];
  return s + ")";
}

}  // namespace

ExpandedPddl WriteExpandedPddl(const PddlDomain& d, const PddlProblem& p) {
  ExpandedWriter w(d, p);
  std::ostringstream dom;
  dom << "; expanded by declutter: objects as constants, quantifiers expanded\n(define (domain " << d.name << ")\n"
      << "  (:requirements :strips :typing :negative-preconditions :equality :disjunctive-preconditions"
         " :conditional-effects"
      << (d.has_total_cost ? " :action-costs" : "") << ")\n  (:types" << TypeDecls(d) << ")\n  (:constants";
  for (const auto& o : p.objects) dom << " " << o.first << " - " << d.types[o.second];
  dom << ")\n  (:predicates";
  for (const auto& sig : d.predicates) dom << " " << Signature(d, sig);
  dom << ")\n";
  if (!d.functions.empty()) {
    dom << "  (:functions";
    for (const auto& sig : d.functions) dom << " " << Signature(d, sig) << " - number";
    dom << ")\n";
  }
  for (const auto& a : d.actions) {
    std::vector<std::string> names(a.num_slots);
    std::vector<int> binding(a.num_slots, -1);
    dom << "  (:action " << a.name << "\n    :parameters (";
    for (std::size_t i = 0; i < a.params.size(); ++i) {
      names[a.params[i].slot] = a.params[i].name;
      dom << (i ? " " : "") << a.params[i].name << " - " << d.types[a.params[i].type];
    }
    dom << ")\n    :precondition " << w.Formula(a.precondition, &binding, names) << "\n    :effect "
        << w.Effect(a.effect, &binding, names) << ")\n";
  }
  dom << ")\n";
  std::ostringstream pr;
  pr << "(define (problem " << p.name << ")\n  (:domain " << d.name << ")\n  (:init\n";
  for (const auto& g : p.init) pr << "    " << AtomText(d, p, g.predicate, g.args) << "\n";
  for (const auto& [key, value] : p.function_values) {
    pr << "    (= (" << d.functions[key.first].name;
    for (int o : key.second) pr << " " << p.objects[o].first;
    pr << ") " << value << ")\n";
  }
  if (p.minimize_total_cost) pr << "    (= (total-cost) 0)\n";
  std::vector<int> gb(p.goal_num_slots, -1);
  pr << "  )\n  (:goal " << w.Formula(p.goal, &gb, std::vector<std::string>(p.goal_num_slots)) << ")\n";
  if (p.minimize_total_cost) pr << "  (:metric minimize (total-cost))\n";
  pr << ")\n";
  return {dom.str(), pr.str()};
}

}  // namespace declutter::pddl
