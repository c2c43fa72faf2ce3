// The rollout video (ffprobe) and the HTML report of a small batch opened in headless Chromium.

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <regex>
#include <set>
#include <string>

#include "common/json_reader.h"
#include "common/paths.h"
#include "common/png_io.h"
#include "common/process.h"
#include "tests/tools/declutter_cli.h"

using namespace declutter;
using declutter::testing::Slurp;
using declutter::testing::Tmp;

namespace {

const std::string kDeclutter = std::string(DECLUTTER_BINARY_DIR) + "/declutter";

// Runs a program (no shell) with stdout and stderr into `log`; fails the test when it does not exit 0.
void MustRun(const std::vector<std::string>& argv, const std::string& log, double timeout_s) {
  ProcessOptions o;
  o.stdout_path = log;
  o.stderr_path = log;
  const ProcessStatus s = RunProcess(argv, o, timeout_s);
  INFO(argv[0] << " " << (argv.size() > 1 ? argv[1] : "") << ": " << s.Describe() << "\n" << Slurp(log));
  REQUIRE(s.Succeeded());
}

// Headless Chromium with its own profile; `--no-sandbox` because tests may run as root.
std::vector<std::string> Chromium(const std::string& profile, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                                   "--disable-extensions", "--disable-dev-shm-usage", "--user-data-dir=" + profile};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Every relative src/href of `html`.
std::vector<std::string> LocalLinks(const std::string& html) {
  std::vector<std::string> links;
  static const std::regex attr(R"((?:src|href)=\"([^\"]*)\")");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it) {
    const std::string link = (*it)[1];
    if (link.empty() || link[0] == '#' || link.rfind("http", 0) == 0 || link.rfind("data:", 0) == 0) continue;
    links.push_back(link);
  }
  return links;
}

}  // namespace

TEST_CASE("run --video writes an H.264 MP4 at 10 fps of simulated time", "[tools][video]") {
  if (!FindProgram("ffmpeg") || !FindProgram("ffprobe")) {
    WARN("skipped: ffmpeg/ffprobe is not installed (tools/setup.sh installs it)");
    return;
  }
  const std::string out = Tmp("video_episode");
  std::filesystem::remove_all(out);
  MustRun({kDeclutter, "run", "--scene", DataPath("scenes/isolated_box.json"),
           "--perception", "ground-truth", "--video", "--images", "--out", out, "--quiet"},
          out + ".log", 600);
  REQUIRE(std::filesystem::exists(out + "/episode.mp4"));
  const nlohmann::json info = LoadJsonFile(out + "/video.json");
  const long frames = info.at("frames").get<long>();
  const double simulated_s = info.at("simulated_s").get<double>();
  CHECK(info.at("fps").get<double>() == 10.0);
  // One frame per 0.1 s of simulated time, from the first physics step to the last.
  CHECK(frames >= 20);
  CHECK(std::abs(frames - (simulated_s * 10.0 + 1)) <= 1.5);

  const std::string probe = out + "/ffprobe.json";
  MustRun({"ffprobe", "-v", "error", "-select_streams", "v:0", "-count_frames", "-show_entries",
           "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames", "-of", "json", out + "/episode.mp4"},
          probe, 120);
  const nlohmann::json p = ParseJson(Slurp(probe), probe);
  REQUIRE(p.contains("streams"));
  REQUIRE(p["streams"].size() == 1);
  const nlohmann::json& s = p["streams"][0];
  CHECK(s.value("codec_name", "") == "h264");
  CHECK(s.value("pix_fmt", "") == "yuv420p");
  CHECK(s.value("r_frame_rate", "") == "10/1");
  CHECK(s.value("width", 0) == info.at("width").get<int>());
  CHECK(s.value("height", 0) == info.at("height").get<int>());
  CHECK(std::stol(s.value("nb_read_frames", std::string("0"))) == frames);

  // The episode's record is the same with and without the video (the trace only reads the world).
  // Ground-truth perception: the depth path's PCL segmentation may differ between processes under
  // load (README "Known limits"), which would hide what this compares.
  const std::string plain = Tmp("video_episode_plain");
  std::filesystem::remove_all(plain);
  MustRun({kDeclutter, "run", "--scene", DataPath("scenes/isolated_box.json"),
           "--perception", "ground-truth", "--out", plain, "--quiet"},
          plain + ".log", 600);
  const nlohmann::json a = LoadJsonFile(out + "/episode.json"), b = LoadJsonFile(plain + "/episode.json");
  CHECK(a["executed"] == b["executed"]);
  REQUIRE(a["steps"].size() == b["steps"].size());
  for (std::size_t i = 0; i < a["steps"].size(); ++i)
    CHECK(a["steps"][i].value("truth_after", nlohmann::json()) == b["steps"][i].value("truth_after", nlohmann::json()));
  // Fixed tile size.
  const RgbImage tile = ReadPngRgb(out + "/step_000_tile.png");
  CHECK(tile.width == 960);
  CHECK(tile.height == 330);
  CHECK(std::filesystem::exists(out + "/step_000_top.svg"));
  CHECK(ReadPngRgb(out + "/contact_sheet.png").width == 960);
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(plain);
}

TEST_CASE("the report of a small batch opens in headless Chromium", "[tools][report][browser]") {
  if (!FindProgram("chromium")) {
    WARN("skipped: chromium is not installed (tools/setup.sh installs it)");
    return;
  }
  const std::string dir = Tmp("report_batch");
  std::filesystem::remove_all(dir);
  // Two episodes of two objects, with sheets and (where ffmpeg is installed) videos.
  std::vector<std::string> batch = {kDeclutter, "batch", "--count", "2", "--objects", "2..2", "--seed", "11",
                                    "--jobs", "2", "--too-wide", "0", "--images", "--out", dir};
  if (FindProgram("ffmpeg")) batch.push_back("--video");
  MustRun(batch, Tmp("report_batch.log"), 900);
  const std::string report = dir + "/report";
  MustRun({kDeclutter, "report", dir, "--out", report}, Tmp("report_cmd.log"), 120);
  const std::string index = report + "/index.html";
  REQUIRE(std::filesystem::exists(index));

  const std::string profile = Tmp("report_chromium_profile");
  std::filesystem::remove_all(profile);
  const std::string dom_path = Tmp("report_dom.html");
  MustRun(Chromium(profile, {"--dump-dom", "file://" + std::filesystem::absolute(index).string()}), dom_path, 120);
  const std::string dom = Slurp(dom_path);
  // One table row per episode, and the summary.
  std::size_t rows = 0;
  for (std::size_t at = dom.find("<tr class=\"episode\""); at != std::string::npos; at = dom.find("<tr class=\"episode\"", at + 1))
    ++rows;
  CHECK(rows == 2);
  CHECK(dom.find("id=\"summary\"") != std::string::npos);
  CHECK(dom.find("<svg") != std::string::npos);
  // Every link of the index and of the episode pages resolves to a file.
  std::set<std::string> pages;
  for (const auto& link : LocalLinks(dom)) {
    INFO("index.html links " << link);
    CHECK(std::filesystem::exists(report + "/" + link));
    if (link.size() > 5 && link.substr(link.size() - 5) == ".html") pages.insert(link);
  }
  CHECK(pages.size() == 2);
  int images = 0, videos = 0;
  for (const auto& page : pages) {
    const std::string page_dom_path = Tmp("report_page_dom.html");
    MustRun(Chromium(profile, {"--dump-dom", "file://" + std::filesystem::absolute(report + "/" + page).string()}),
            page_dom_path, 120);
    const std::string page_dom = Slurp(page_dom_path);
    const std::string base = std::filesystem::path(report + "/" + page).parent_path().string();
    for (const auto& link : LocalLinks(page_dom)) {
      INFO(page << " links " << link);
      CHECK(std::filesystem::exists(base + "/" + link));
      images += link.find("contact_sheet.png") != std::string::npos;
      videos += link.find("episode.mp4") != std::string::npos;
    }
    CHECK(page_dom.find("class=\"step\"") != std::string::npos);
  }
  CHECK(images == 2);
  if (FindProgram("ffmpeg")) CHECK(videos == 2);

  // A screenshot that is not blank: many colours, a good share of non-white pixels.
  const std::string shot = Tmp("report_screenshot.png");
  std::filesystem::remove(shot);
  MustRun(Chromium(profile, {"--screenshot=" + shot, "--window-size=1200,1400", "--hide-scrollbars",
                             "file://" + std::filesystem::absolute(index).string()}),
          Tmp("report_screenshot.log"), 120);
  const RgbImage im = ReadPngRgb(shot);
  CHECK(im.width == 1200);
  std::set<int> colours;
  long inked = 0;
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const std::uint8_t* p = im.at(u, v);
      colours.insert((p[0] << 16) | (p[1] << 8) | p[2]);
      inked += p[0] < 200 || p[1] < 200 || p[2] < 200;
    }
  CHECK(colours.size() > 50);
  CHECK(inked > 0.02 * im.width * im.height);
  std::filesystem::remove_all(profile);
  std::filesystem::remove_all(dir);
}
