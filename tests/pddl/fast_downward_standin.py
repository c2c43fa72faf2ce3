#!/usr/bin/env python3
"""A stand-in for Fast Downward's driver (fast-downward.py), for declutter's contract tests.

Fast Downward is not packaged for Debian, so the tests run declutter's Fast Downward backend against
this program, which follows the driver's documented contract (driver/arguments.py, returncodes.py):

  fast-downward.py [DRIVER OPTIONS] [DOMAIN] PROBLEM [COMPONENT OPTIONS]

- driver options come before the input files: --version/-v (print the version, exit 0), --alias A,
  --plan-file FILE (default sas_plan), --{translate,search,validate,overall}-{time,memory}-limit L
  (L = digits with an optional s/m/h or K/M/G suffix), --sas-file, --keep-sas-file, --log-level,
  --build, --debug, --validate, --translate, --search, --run-all, --cleanup;
- component options follow the files; `--search CONFIG` passes the search configuration;
  --alias and search options exclude each other (exit 36, DRIVER_INPUT_ERROR, as every usage error);
- the plan is written to FILE in sas_plan format ("(action args)" lines, then
  "; cost = N (general cost)" or "(unit cost)"); an anytime configuration writes FILE.1, FILE.2, ...,
  each cheaper than the one before;
- LM-cut (astar(lmcut())) refuses tasks with axioms (Fast Downward makes axioms of quantified or
  negated-existential preconditions and of derived predicates) and with conditional effects:
  exit 34 (SEARCH_UNSUPPORTED);
- exit codes: 0 plan found, 11 proven unsolvable, 12 incomplete search found none, 22/23/24 out of
  memory / time (an anytime configuration may have written plans before), 31 translator input error,
  34 unsupported, 35 driver critical error, 36 driver input error.

It supports the configurations declutter uses: `--search astar(lmcut())` (declutter plan --search
astar), `--alias lama-first` (--search gbfs) and `--alias seq-sat-lama-2011` (gbfs, then astar; each
plan written only when cheaper). The plans are real: it runs `declutter plan` (the program named by
$DECLUTTER_FD_STANDIN_PLANNER) on the same files.

$DECLUTTER_FD_STANDIN_EXIT=N makes it end as Fast Downward does with exit code N (with plans where
Fast Downward would have written them: 1-3 after the plan, 22-24 with an anytime configuration after
its first plan), so that every documented code can be tested. $DECLUTTER_FD_STANDIN_LOG=FILE appends
each call's arguments (one line, tab-separated) to FILE.
"""

import os
import re
import subprocess
import sys

VERSION = "24.06+declutter-standin"

NAMES = {
    0: "SUCCESS", 1: "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY", 2: "SEARCH_PLAN_FOUND_AND_OUT_OF_TIME",
    3: "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY_AND_TIME", 10: "TRANSLATE_UNSOLVABLE", 11: "SEARCH_UNSOLVABLE",
    12: "SEARCH_UNSOLVED_INCOMPLETE", 20: "TRANSLATE_OUT_OF_MEMORY", 21: "TRANSLATE_OUT_OF_TIME",
    22: "SEARCH_OUT_OF_MEMORY", 23: "SEARCH_OUT_OF_TIME", 24: "SEARCH_OUT_OF_MEMORY_AND_TIME",
    30: "TRANSLATE_CRITICAL_ERROR", 31: "TRANSLATE_INPUT_ERROR", 32: "SEARCH_CRITICAL_ERROR",
    33: "SEARCH_INPUT_ERROR", 34: "SEARCH_UNSUPPORTED", 35: "DRIVER_CRITICAL_ERROR", 36: "DRIVER_INPUT_ERROR",
    37: "DRIVER_UNSUPPORTED",
}
MESSAGES = {
    11: "Completely explored state space -- no solution!",
    12: "Search stopped without finding a solution.",
    22: "Failed to allocate memory.",
    23: "Time limit reached. Abort search.",
    24: "Time limit reached and memory exhausted.",
    31: "Error: could not parse the task.",
    33: "Error: invalid search input.",
    34: "This configuration does not support axioms!",
    35: "Driver critical error.",
    36: "Driver input error.",
}

FLAGS = {"-v", "--version", "--show-aliases", "--run-all", "--translate", "--search", "--debug", "--validate",
         "--keep-sas-file", "--cleanup", "--portfolio-single-plan"}
VALUED = {"--alias", "--build", "--log-level", "--plan-file", "--sas-file", "--portfolio", "--portfolio-bound"}
for component in ("translate", "search", "validate", "overall"):
    VALUED |= {"--%s-time-limit" % component, "--%s-memory-limit" % component}
ALIASES = {"lama-first": "gbfs", "seq-sat-lama-2011": "anytime", "seq-opt-lmcut": "astar"}


def fail(code, message):
    print(message, file=sys.stderr)
    print("search exit code: %d (%s)" % (code, NAMES.get(code, "?")))
    sys.exit(code)


def usage_error(message):
    print("usage: fast-downward.py [-h] [-v] [--show-aliases] ... INPUT_FILE1 [INPUT_FILE2] [COMPONENT_OPTION ...]",
          file=sys.stderr)
    fail(36, "fast-downward.py: error: " + message)


def parse_sexp(text):
    """The PDDL text as nested lists of lower-case tokens (comments dropped)."""
    text = re.sub(r";[^\n]*", " ", text).lower()
    tokens = re.findall(r"[()]|[^\s()]+", text)
    stack = [[]]
    for t in tokens:
        if t == "(":
            stack.append([])
        elif t == ")":
            if len(stack) == 1:
                raise ValueError("unbalanced ')'")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(t)
    if len(stack) != 1:
        raise ValueError("'(' is never closed")
    return stack[0]


def needs_axioms(formula, positive=True):
    """Fast Downward's translator brings conditions into negation normal form, compiles positive
    existentials into parameters and splits disjunctions, but makes axioms of universal quantifiers:
    a `forall` in positive position or an `exists` under a negation."""
    if not isinstance(formula, list) or not formula:
        return False
    head = formula[0]
    if head == "not":
        return any(needs_axioms(f, not positive) for f in formula[1:])
    if (head == "forall" and positive) or (head == "exists" and not positive):
        return True
    if head in ("forall", "exists"):
        return needs_axioms(formula[2], positive) if len(formula) > 2 else False
    if head == "imply":
        return len(formula) == 3 and (needs_axioms(formula[1], not positive) or needs_axioms(formula[2], positive))
    if head in ("and", "or"):
        return any(needs_axioms(f, positive) for f in formula[1:])
    return False  # an atom or (= a b)


def has_conditional_effects(effect):
    if not isinstance(effect, list):
        return False
    if effect and effect[0] == "when":
        return True
    return any(has_conditional_effects(e) for e in effect)


def task_features(domain_text):
    """(axioms, conditional effects) of a domain."""
    domain = parse_sexp(domain_text)
    if not domain or not isinstance(domain[0], list) or domain[0][:1] != ["define"]:
        raise ValueError("not a PDDL domain")
    axioms = conditional = False
    for part in domain[0][1:]:
        if not isinstance(part, list) or not part:
            continue
        if part[0] == ":derived":
            axioms = True
        if part[0] == ":action":
            for key, value in zip(part[1:], part[2:]):
                if key == ":precondition" and needs_axioms(value):
                    axioms = True
                if key == ":effect" and has_conditional_effects(value):
                    conditional = True
    return axioms, conditional


def check_limit(value, units):
    if not re.match(r"^\d+[%s]?$" % units, value, flags=re.I):
        usage_error("malformed limit parameter: %s" % value)


def time_limit_s(value):
    m = re.match(r"^(\d+)([smh]?)$", value, flags=re.I)
    return int(m.group(1)) * {"": 1, "s": 1, "m": 60, "h": 3600}[m.group(2).lower()]


def run_declutter(search, domain, problem, plan_file, limit_s):
    planner = os.environ.get("DECLUTTER_FD_STANDIN_PLANNER", "")
    if not planner:
        fail(35, "stand-in: DECLUTTER_FD_STANDIN_PLANNER (the declutter binary) is not set")
    cmd = [planner, "plan", domain, problem, "--search", search, "--plan-file", plan_file]
    if limit_s is not None:
        cmd += ["--time-limit", str(max(1, limit_s))]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    sys.stdout.write(p.stderr)
    return p.returncode


def plan_cost(path):
    with open(path) as f:
        m = re.search(r"; cost = (\d+)", f.read())
    return int(m.group(1)) if m else None


def main(argv):
    log = os.environ.get("DECLUTTER_FD_STANDIN_LOG")
    if log:
        with open(log, "a") as f:
            f.write("\t".join(argv) + "\n")
    opts = {}
    i = 0
    while i < len(argv) and argv[i].startswith("-") and argv[i] != "-":
        a = argv[i]
        if a == "--":
            i += 1
            break
        if a in ("-h", "--help"):
            print(__doc__)
            return 0
        name, eq, value = a.partition("=")
        if name in VALUED:
            if not eq:
                if i + 1 >= len(argv):
                    usage_error("argument %s: expected one argument" % name)
                i += 1
                value = argv[i]
            opts[name] = value
        elif a in FLAGS:
            opts[a] = True
        else:
            # argparse itself exits 2 on an unknown option before the input files.
            print("fast-downward.py: error: unrecognized arguments: %s" % a, file=sys.stderr)
            return 2
        i += 1
    if opts.get("-v") or opts.get("--version"):
        print(VERSION)
        return 0
    rest = argv[i:]
    files = []
    while rest and not (rest[0].startswith("-") and rest[0] != "-"):
        files.append(rest.pop(0))
    search_options = [o for o in rest if o not in ("--search-options", "--translate-options")]
    for name, value in opts.items():
        if name.endswith("-time-limit"):
            check_limit(value, "smh")
        if name.endswith("-memory-limit"):
            check_limit(value, "kmg")
    if "--alias" in opts and search_options:
        usage_error("cannot combine --alias with options for search component")
    if "--alias" in opts:
        if opts["--alias"] not in ALIASES:
            usage_error("unknown alias: %r" % opts["--alias"])
        config = ALIASES[opts["--alias"]]
    elif search_options:
        if search_options[0] != "--search" or len(search_options) != 2:
            usage_error("stand-in: component options must be --search CONFIG, got %s" % " ".join(search_options))
        if re.sub(r"\s", "", search_options[1]) != "astar(lmcut())":
            usage_error("stand-in: supports --search astar(lmcut()) only, got %s" % search_options[1])
        config = "astar"
    else:
        fail(36, "search needs --alias, --portfolio, or search options")
    if len(files) == 1:
        files = [os.path.join(os.path.dirname(files[0]), "domain.pddl"), files[0]]
    if len(files) != 2:
        usage_error("translator needs one or two input files")
    domain, problem = files
    plan_file = opts.get("--plan-file", "sas_plan")
    limit = opts.get("--overall-time-limit") or opts.get("--search-time-limit")
    limit_s = time_limit_s(limit) if limit else None

    print("INFO     planner version: %s" % VERSION)
    print("INFO     Running translator.")
    try:
        with open(domain) as f:
            axioms, conditional = task_features(f.read())
        with open(problem) as f:
            parse_sexp(f.read())
    except (OSError, ValueError) as e:
        fail(31, "translate: %s" % e)
    print("INFO     Running search (release).")
    for name in os.listdir(os.path.dirname(plan_file) or "."):
        base = os.path.basename(plan_file)
        if name == base or re.match(re.escape(base) + r"\.\d+$", name):
            os.remove(os.path.join(os.path.dirname(plan_file) or ".", name))
    forced = os.environ.get("DECLUTTER_FD_STANDIN_EXIT")
    forced = int(forced) if forced not in (None, "") else None

    if config == "astar" and axioms:
        fail(34, MESSAGES[34])
    if config == "astar" and conditional:
        fail(34, "This configuration does not support conditional effects (operator grasp)!")
    if forced is not None and forced not in (0, 1, 2, 3, 22, 23, 24):
        fail(forced, MESSAGES.get(forced, "exit %d" % forced))
    if forced in (22, 23, 24) and config != "anytime":
        fail(forced, MESSAGES[forced])

    if config == "anytime":
        # seq-sat-lama-2011: a first plan from greedy search, then better ones (written only when cheaper).
        n = 0
        best = None
        for search in ("gbfs", "astar"):
            path = "%s.%d" % (plan_file, n + 1)
            code = run_declutter(search, domain, problem, path, limit_s)
            if code == 3:
                fail(11, MESSAGES[11])
            if code == 4:
                fail(23, MESSAGES[23])
            if code != 0:
                fail(35, "stand-in: declutter plan exited %d" % code)
            cost = plan_cost(path)
            if best is None or (cost is not None and cost < best):
                best = cost
                n += 1
            else:
                os.remove(path)
            if forced in (22, 23, 24):
                fail(forced, MESSAGES[forced])  # stopped by the limit after its first plan
    else:
        code = run_declutter("astar" if config == "astar" else "gbfs", domain, problem, plan_file, limit_s)
        if code == 3:
            fail(11, MESSAGES[11])
        if code == 4:
            fail(23, MESSAGES[23])
        if code != 0:
            fail(35, "stand-in: declutter plan exited %d" % code)
    code = forced if forced is not None else 0
    print("search exit code: %d (%s)" % (code, NAMES[code]))
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
