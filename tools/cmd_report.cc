// `declutter report DIR [DIR2]`: a static HTML report of an episode, a batch or merged shards.

#include <chrono>
#include <cstdio>

#include "common/error.h"
#include "tools/cli.h"
#include "tools/report.h"

namespace declutter::tools {
namespace {

constexpr const char* kReportHelp =
    "usage: declutter report DIR [DIR2] [--out OUT] [--title TEXT]\n\n"
    "Writes a self-contained static HTML report (OUT/index.html; open it in any browser, nothing is\n"
    "fetched from the network) of\n"
    "  - an episode directory (`declutter run --out DIR`): its metrics, contact sheet, rollout video,\n"
    "    and per step the action, the plan, the stage times, the facts with their reasons;\n"
    "  - a batch directory (`declutter batch --out DIR`, or `declutter merge --out DIR` of shards):\n"
    "    the summary with 95% intervals (bootstrap over episodes), plots (time per action by stage,\n"
    "    removal against object count, outcomes and failures), a sortable table of the episodes and\n"
    "    one page per episode as above (run the batch with --images / --video for sheets and videos).\n"
    "With a second batch DIR2 it adds a paired comparison (the same seeds in both).\n"
    "Contact sheets, videos and records are hard-linked (or copied) into OUT, so OUT can be moved.\n\n"
    "options:\n"
    "  --out OUT      output directory (default DIR/report)\n"
    "  --title TEXT   the page title (default: the directory's name)\n\n"
    "exit codes: 0 written; 2 a directory is neither an episode nor a batch, or a file is malformed\n\n"
    "examples:\n"
    "  declutter run --random 6 --seed 1 --images --video --out episodes/demo && declutter report episodes/demo\n"
    "  declutter batch --count 20 --seed 0 --jobs 2 --images --out exp/b && declutter report exp/b\n"
    "  declutter report exp/push_grasp exp/grasp_only --out exp/compare\n";

int RunReport(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}, {"title"}}, "report");
  if (args.positional().empty() || args.positional().size() > 2)
    throw BadInput("declutter report: expected DIR (an episode or batch directory) and optionally a second batch DIR2 "
                   "(see 'declutter report --help')");
  ReportOptions o;
  o.inputs = args.positional();
  o.out = args.Str("out", o.inputs[0] + "/report");
  o.title = args.Str("title", "");
  const auto t0 = std::chrono::steady_clock::now();
  const ReportResult r = WriteReport(o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("report: %s (%d episode page%s, %.1f s)\n", r.index_html.c_str(), r.episodes, r.episodes == 1 ? "" : "s", s);
  if (r.missing > 0)
    std::fprintf(stderr, "declutter report: note: %d episodes have no readable episode.json (listed without a page body)\n",
                 r.missing);
  return 0;
}

const bool kReport = RegisterCommand({"report", "write a static HTML report of an episode or a batch", kReportHelp, &RunReport});

}  // namespace
}  // namespace declutter::tools
