// `pushgrasp serve`'s server, in-process on a free loopback port, driven over HTTP: bad requests get
// clear errors and change nothing, nothing is written outside the session's temporary folder, the
// server keeps serving through concurrent and broken clients, and the live evaluation and the
// downloaded scenario give what the library gives.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/tradeoff.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/records/tradeoff_report_input.h"
#include "pushgrasp/scenario/config.h"
#include "server.h"
#include "workbench.h"
#include <httplib.h>  // last: its <resolv.h> breaks Eigen's headers included after it

namespace pushgrasp::serve {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kSource = PUSHGRASP_SOURCE_DIR;

// A server on a free port with TMPDIR a fresh folder of the test's own, so that everything it
// writes can be listed.
class ServeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "serve_test_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    tmp_ = pattern;
    setenv("TMPDIR", tmp_.c_str(), 1);
    ServerOptions options;
    options.port = 0;
    options.threads = 2;
    server_ = std::make_unique<Server>(options);
    runner_ = std::thread([this] { server_->Run(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->Port());
    client_->set_read_timeout(60);
    for (int i = 0; i < 100 && !client_->Get("/"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  void TearDown() override {
    client_.reset();
    server_->Stop();
    runner_.join();
    const fs::path folder = server_->Folder();
    server_.reset();
    EXPECT_FALSE(fs::exists(folder)) << "the sessions' folder outlives the server";
    EXPECT_TRUE(fs::is_empty(tmp_)) << "the server left something in TMPDIR";
    fs::remove_all(tmp_);
    unsetenv("TMPDIR");
  }

  // POST `body` (JSON unless a content type is given) in `session`; the reply as status and JSON.
  std::pair<int, Json> Post(const std::string& path, const std::string& body, const std::string& session = "",
                            const std::string& type = "application/json") {
    httplib::Headers headers;
    if (!session.empty()) headers.emplace("X-Pushgrasp-Session", session);
    const auto res = client_->Post(path.c_str(), headers, body, type.c_str());
    if (!res) return {-1, Json()};
    return {res->status, Json::parse(res->body, nullptr, false)};
  }
  std::pair<int, std::string> Get(const std::string& path, const std::string& session) {
    const auto res = client_->Get(path.c_str(), httplib::Headers{{"X-Pushgrasp-Session", session}});
    if (!res) return {-1, ""};
    return {res->status, res->body};
  }
  std::string NewSession() {
    const auto [status, state] = Post("/api/session", "{}");
    EXPECT_EQ(status, 200) << state.dump();
    return state.value("session", "");
  }
  // Polls the session's job until it is no longer running.
  Json Wait(const std::string& session) {
    for (;;) {
      const Json job = Json::parse(Get("/api/job", session).second);
      if (job["state"] != "running") return job;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // Every file under the test's TMPDIR outside the sessions' folder.
  std::vector<std::string> StrayFiles() const {
    std::vector<std::string> stray;
    for (const auto& entry : fs::recursive_directory_iterator(tmp_)) {
      const fs::path p = entry.path();
      if (p != server_->Folder() && std::mismatch(server_->Folder().begin(), server_->Folder().end(), p.begin(), p.end()).first !=
                                        server_->Folder().end())
        stray.push_back(p.string());
    }
    return stray;
  }
  bool StillServing() {
    const auto res = client_->Get("/");
    return res && res->status == 200 && res->body.find("pushgrasp workbench") != std::string::npos;
  }

  fs::path tmp_;
  std::unique_ptr<Server> server_;
  std::thread runner_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(ServeTest, ServesThePageFromMemoryAndOpensTheBundledDefault) {
  const auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  const auto script = client_->Get("/app.js");
  ASSERT_TRUE(script);
  EXPECT_NE(script->body.find("/api/session"), std::string::npos);
  const auto [status, state] = Post("/api/session", "{}");
  ASSERT_EQ(status, 200);
  EXPECT_EQ(state["opened"], "default.yaml");
  EXPECT_EQ(state["part"]["name"], "tape_dispenser");
  EXPECT_GT(state["candidates"]["candidates"].size(), 100u);
  bool friction = false;
  for (const Json& f : state["form"]) friction = friction || (f["key"] == "gripper.friction" && f["value"] == "0.5");
  EXPECT_TRUE(friction) << "the form gives gripper.friction its value";
  const auto missing = client_->Get("/no/such/page");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_NE(Json::parse(missing->body)["error"].get<std::string>().find("no such page"), std::string::npos);
}

TEST_F(ServeTest, MalformedJsonIsAClearErrorAndChangesNothing) {
  const std::string session = NewSession();
  for (const std::string& body : {std::string("{\"key\": \"gripper.friction\", "), std::string("[1, 2]"), std::string("\xff\xfe")}) {
    const auto [status, reply] = Post("/api/set", body, session);
    EXPECT_EQ(status, 400) << body;
    EXPECT_NE(reply["error"].get<std::string>().find("request body"), std::string::npos) << reply.dump();
  }
  const auto [status, reply] = Post("/api/evaluate", "{\"grasp\": {\"center\": [\"a\", 1], \"angle_deg\": 0, \"opening\": 180}}", session);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(reply["field"], "grasp.center");
  EXPECT_EQ(Json::parse(Get("/api/job", session).second)["state"], "none") << "no job was started";
  EXPECT_TRUE(StillServing());
}

TEST_F(ServeTest, ABadSettingGetsTheCliMessageNamingItsField) {
  const std::string session = NewSession();
  const auto [status, reply] = Post("/api/set", R"({"key": "gripper.friction", "value": "-1"})", session);
  EXPECT_EQ(status, 400);
  EXPECT_EQ(reply["field"], "gripper.friction");
  try {  // the very message of `pushgrasp ... --set gripper.friction=-1`
    LoadScenario(kSource + "/configs/default.yaml", {"gripper.friction=-1"});
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_EQ(reply["error"], e.what());
  }
  const auto [unknown, why] = Post("/api/set", R"({"key": "part.file", "value": "/etc/passwd"})", session);
  EXPECT_EQ(unknown, 400);
  EXPECT_EQ(why["field"], "part.file");
  // The refused values left the scenario as it was.
  const Json state = Json::parse(Get("/api/state", session).second);
  for (const Json& f : state["form"])
    if (f["key"] == "gripper.friction") {
      EXPECT_EQ(f["value"], "0.5");
    }
}

TEST_F(ServeTest, AnOversizedUploadIsRefusedBeforeAnythingIsStored) {
  const std::string session = NewSession();
  const std::string big(kMaxUploadBytes + 1, 'x');
  const auto [status, reply] = Post("/api/open?name=big.dxf", big, session, "application/octet-stream");
  EXPECT_EQ(status, 413);
  EXPECT_NE(reply.value("error", "").find("larger than the limit of 8 MiB"), std::string::npos) << reply.dump();
  for (const auto& entry : fs::recursive_directory_iterator(server_->Folder()))
    EXPECT_NE(entry.path().filename(), "big.dxf");
  EXPECT_TRUE(StillServing());
}

TEST_F(ServeTest, PathTraversalInAnyFileParameterIsRefused) {
  const std::string session = NewSession();
  const std::string dxf = [] {
    std::ifstream in(kSource + "/tests/fixtures/cad/tape_dispenser.dxf");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  for (const std::string name : {"../evil.dxf", "..%2F..%2Fevil.dxf", "%2Ftmp%2Fevil.dxf", "a%2Fb.dxf", ".hidden.dxf", "evil.sh"}) {
    const auto [status, reply] = Post("/api/open?name=" + name, dxf, session, "application/octet-stream");
    EXPECT_EQ(status, 400) << name;
    EXPECT_EQ(reply["field"], "file") << name;
    EXPECT_NE(reply["error"].get<std::string>().find("plain file name"), std::string::npos) << reply.dump();
  }
  // An uploaded scenario may not reach a part outside the session's folder.
  const fs::path outside = tmp_ / "outside.yaml";
  std::ofstream(outside) << "name: outside\nvertices: [[0, 0], [50, 0], [50, 30], [0, 30]]\n";
  const auto [status, reply] = Post("/api/open?name=s.yaml",
                                    "part:\n  file: ../../../outside.yaml\ngripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}\n",
                                    session, "application/octet-stream");
  EXPECT_EQ(status, 400);
  EXPECT_NE(reply["error"].get<std::string>().find("may only name a part uploaded to this session"), std::string::npos) << reply.dump();
  fs::remove(outside);
  const auto [bundled, why] = Post("/api/open", R"({"bundled": "../README.md"})", session);
  EXPECT_EQ(bundled, 400);
  EXPECT_NE(why["error"].get<std::string>().find("not a bundled scenario"), std::string::npos);
  EXPECT_EQ(Get("/api/download/..%2F..%2Fetc%2Fpasswd", session).first, 404);
  EXPECT_EQ(Get("/api/download/../../etc/passwd", session).first, 404);
  EXPECT_TRUE(StrayFiles().empty()) << StrayFiles().front();
  // A good upload of the same drawing opens it, with the gripper and uncertainty of the scenario before.
  const auto [good, state] = Post("/api/open?name=tape.dxf", dxf, session, "application/octet-stream");
  ASSERT_EQ(good, 200) << state.dump();
  EXPECT_EQ(state["opened"], "tape.dxf");
  EXPECT_TRUE(fs::exists(server_->Folder() / "session1" / "uploads" / "tape.dxf"));
  EXPECT_TRUE(StrayFiles().empty());
}

TEST_F(ServeTest, ConcurrentRequestsAreAllAnswered) {
  constexpr int kClients = 8;
  std::vector<std::thread> clients;
  std::vector<int> failures(kClients, 0);
  std::vector<std::string> ids(kClients);
  for (int c = 0; c < kClients; ++c)
    clients.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", server_->Port());
      client.set_read_timeout(60);
      const auto session = client.Post("/api/session", "{}", "application/json");
      if (!session || session->status != 200) {
        ++failures[c];
        return;
      }
      ids[c] = Json::parse(session->body)["session"];
      const httplib::Headers headers = {{"X-Pushgrasp-Session", ids[c]}};
      for (int i = 0; i < 5; ++i) {
        const std::string body = R"({"key": "gripper.friction", "value": ")" + std::to_string(0.1 * (c + 1)) + "\"}";
        const auto set = client.Post("/api/set", headers, body, "application/json");
        const auto state = client.Get("/api/state", headers);
        if (!set || set->status != 200 || !state || state->status != 200) ++failures[c];
      }
    });
  for (std::thread& t : clients) t.join();
  for (int c = 0; c < kClients; ++c) EXPECT_EQ(failures[c], 0) << "client " << c;
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::unique(ids.begin(), ids.end()), ids.end()) << "sessions are distinct";
  EXPECT_TRUE(StillServing());
}

TEST_F(ServeTest, OneJobAtATimeAndCancellable) {
  const std::string session = NewSession();
  Post("/api/set", R"({"key": "planner.budget", "value": "100000000"})", session);
  const auto [started, job] = Post("/api/rank", "{}", session);
  ASSERT_EQ(started, 200) << job.dump();
  const auto [busy, reply] = Post("/api/plan", "{}", session);
  EXPECT_EQ(busy, 409);
  EXPECT_EQ(reply["field"], "job");
  const auto [cancelled, status] = Post("/api/cancel", "{}", session);
  EXPECT_EQ(cancelled, 200);
  EXPECT_EQ(Wait(session)["state"], "cancelled");
}

// Sends `bytes` of a request on a raw socket and closes it without reading the answer.
void Abandon(int port, const std::string& bytes) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(send(fd, bytes.data(), bytes.size(), 0), static_cast<ssize_t>(bytes.size()));
  close(fd);
}

TEST_F(ServeTest, AClientDisconnectingMidJobLeavesTheServerServing) {
  const std::string session = NewSession();
  Post("/api/set", R"({"key": "planner.budget", "value": "100000000"})", session);
  // The job is the session's, not the connection's: the client that started it goes away.
  Abandon(server_->Port(), "POST /api/rank HTTP/1.1\r\nHost: x\r\nX-Pushgrasp-Session: " + session +
                               "\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}");
  // A client that stops in the middle of an upload.
  Abandon(server_->Port(), "POST /api/open?name=cut.dxf HTTP/1.1\r\nHost: x\r\nX-Pushgrasp-Session: " + session +
                               "\r\nContent-Length: 100000\r\n\r\n0\nSECTION\n");
  Abandon(server_->Port(), "GARBAGE\r\n\r\n");
  for (int i = 0; i < 100 && Json::parse(Get("/api/job", session).second)["state"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(Json::parse(Get("/api/job", session).second)["state"], "running");
  EXPECT_TRUE(StillServing());
  EXPECT_EQ(Get("/api/state", session).first, 200);
  EXPECT_FALSE(fs::exists(server_->Folder() / "session1" / "uploads" / "cut.dxf"));
  Post("/api/cancel", "{}", session);
  EXPECT_EQ(Wait(session)["state"], "cancelled");
  EXPECT_TRUE(StrayFiles().empty());
}

TEST_F(ServeTest, LiveEvaluationIsEvaluateQualityAndTheDownloadReproducesIt) {
  const std::string session = NewSession();
  ASSERT_EQ(Post("/api/set", R"({"key": "uncertainty.position_std", "value": "25"})", session).first, 200);
  ASSERT_EQ(Post("/api/set", R"({"key": "uncertainty.orientation_std_deg", "value": "15"})", session).first, 200);
  const auto [status, job] = Post("/api/evaluate", R"({"grasp": {"center": [75, 30], "angle_deg": 10, "opening": 180}})", session);
  ASSERT_EQ(status, 200) << job.dump();
  const Json done = Wait(session);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const Json& result = done["result"];
  EXPECT_EQ(result["samples"], std::end(kLiveStages)[-1]);

  // The library on the same scenario, grasp, seed and samples.
  const Scenario scenario = LoadScenario(kSource + "/configs/default.yaml",
                                         {"uncertainty.position_std=25", "uncertainty.orientation_std_deg=15",
                                          "grasp.center=[75, 30]", "grasp.angle_deg=10", "grasp.opening=180"});
  QualityOptions options;
  options.samples = result["samples"];
  options.seed = scenario.evaluation.seed;
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const QualityResult expected = EvaluateQuality(scene, scenario.grasp, scenario.uncertainty, options, {.threads = 2});
  EXPECT_EQ(result["quality"].get<double>(), expected.quality);
  EXPECT_EQ(result["ci_low"].get<double>(), expected.ci_low);
  EXPECT_EQ(result["outcomes"]["force_closure"].get<std::int64_t>(), expected.successes);

  // The downloaded scenario, loaded as a file, gives the very same evaluation.
  const auto [got, yaml] = Get("/api/download/scenario.yaml", session);
  ASSERT_EQ(got, 200);
  const fs::path file = tmp_ / "downloaded.yaml";
  std::ofstream(file) << yaml;
  const Scenario downloaded = LoadScenario(file.string());
  fs::remove(file);
  const Scene scene2(downloaded.part, downloaded.gripper, downloaded.simulation);
  const QualityResult again = EvaluateQuality(scene2, downloaded.grasp, downloaded.uncertainty, options, {.threads = 2});
  EXPECT_EQ(again.quality, expected.quality) << yaml;
  EXPECT_EQ(again.successes, expected.successes);
  EXPECT_EQ(downloaded.uncertainty.position_std, 25);
  EXPECT_EQ(Get("/api/download/plan.json", session).first, 404) << "no plan yet";
}

TEST_F(ServeTest, TheOutcomeStripIsTheEvaluationsFirstSamplesAndAReplayHasItsSteps) {
  const std::string session = NewSession();
  const std::string grasp = R"("grasp": {"center": [75, 30], "angle_deg": 0, "opening": 180})";
  const auto [status, strip] = Post("/api/runs", "{" + grasp + R"(, "samples": 16})", session);
  ASSERT_EQ(status, 200) << strip.dump();
  ASSERT_EQ(strip["runs"].size(), 16u);
  int shown = 0;
  for (const Json& run : strip["runs"]) shown += run["success"].get<bool>();
  const Scenario scenario = LoadScenario(kSource + "/configs/default.yaml");
  QualityOptions options;
  options.samples = 16;
  options.seed = scenario.evaluation.seed;
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  EXPECT_EQ(shown, EvaluateQuality(scene, scenario.grasp, scenario.uncertainty, options, {.threads = 2}).successes)
      << "the strip shows samples 0..15 of the evaluation's stream";

  const auto [replayed, one] = Post("/api/runs", "{" + grasp + R"(, "error": {"dx": 0, "dy": 0, "dtheta_deg": 0}})", session);
  ASSERT_EQ(replayed, 200) << one.dump();
  const Json& run = one["runs"][0];
  EXPECT_EQ(run["outcome"], "force_closure");
  ASSERT_GT(run["frames"].size(), 2u);
  EXPECT_EQ(run["frames"].back()["phase"], "close");
  EXPECT_EQ(run["steps"].get<std::size_t>(), run["frames"].size()) << "a frame per simulation step";
  EXPECT_EQ(one["friction"], 0.5);
  for (const std::string bad : {"0", "65", "\"many\""}) {
    const auto [refused, why] = Post("/api/runs", "{" + grasp + ", \"samples\": " + bad + "}", session);
    EXPECT_EQ(refused, 400) << bad;
    EXPECT_EQ(why["field"], "samples");
  }
}

TEST_F(ServeTest, TheFormGivesEachKeyItsUnitRangeAndDocFromItsDeclaration) {
  const auto [status, state] = Post("/api/session", "{}");
  ASSERT_EQ(status, 200);
  std::map<std::string, Json> form;
  for (const Json& f : state["form"]) form[f["key"]] = f;
  ASSERT_TRUE(form.count("uncertainty.position_std"));
  EXPECT_EQ(form["uncertainty.position_std"]["unit"], "mm") << "a length is in the scenario's unit";
  EXPECT_EQ(form["uncertainty.position_std"]["range"], ">= 0");
  EXPECT_EQ(form["uncertainty.position_std"]["min"], 0);
  EXPECT_FALSE(form["uncertainty.position_std"].contains("max"));
  std::string declared_doc;  // the declaration's own line, not a copy of it
  const Uncertainty defaults;
  VisitConfigKeys(defaults, [&](const FieldSpec& spec, const auto&) {
    if (spec.key == "position_std") declared_doc = spec.doc;
  });
  ASSERT_FALSE(declared_doc.empty());
  EXPECT_EQ(form["uncertainty.position_std"]["doc"], declared_doc);
  EXPECT_EQ(form["planner.budget"]["kind"], "integer");
  EXPECT_EQ(form["plan.validation_samples"]["unit"], "samples");
  EXPECT_FALSE(form["plan.tie_break"]["choices"].empty());
  for (const char* key : {"part.thickness", "part.density", "part.mass"}) EXPECT_TRUE(form.count(key)) << key;
  EXPECT_FALSE(form.count("part.vertices")) << "the part's outline is opened as a file";
  const std::string session = state["session"];
  // The part's mass keys are valid only together: one alone is refused, both at once taken.
  const auto [alone, why_alone] = Post("/api/set", R"({"key": "part.thickness", "value": "5"})", session);
  EXPECT_EQ(alone, 400);
  EXPECT_NE(why_alone["error"].get<std::string>().find("needs part.density"), std::string::npos) << why_alone.dump();
  ASSERT_EQ(Post("/api/set", R"({"key": "gripper.grip_force", "value": "20"})", session).first, 200);
  const auto [both, with_mass] = Post("/api/set", R"({"edits": [{"key": "part.thickness", "value": "5"}, {"key": "part.mass", "value": "0.2"}]})", session);
  ASSERT_EQ(both, 200) << with_mass.dump();
  const auto [got, yaml] = Get("/api/download/scenario.yaml", session);  // the mass keys in its part section
  ASSERT_EQ(got, 200);
  const fs::path file = tmp_ / "downloaded.yaml";
  std::ofstream(file) << yaml;
  ScenarioRequest request;
  request.grasp_required = false;
  const Scenario downloaded = LoadScenario(file.string(), {}, request);
  fs::remove(file);
  EXPECT_EQ(downloaded.part.mass_properties.thickness, 5) << yaml;
  EXPECT_EQ(downloaded.part.mass_properties.mass, 0.2);
  const auto [refused, why] = Post("/api/set", R"({"key": "part.thickness", "value": "-5"})", session);
  EXPECT_EQ(refused, 400);
  EXPECT_EQ(why["field"], "part.thickness");
  EXPECT_NE(why["error"].get<std::string>().find(">= 0"), std::string::npos) << "the declared range: " << why.dump();
}

// The workbench's report.html is `plan --out`'s for the same scenario, seed and budget: the same
// bytes but where they name the scenario (the page calls it default.yaml) and the CLI's output flags.
TEST_F(ServeTest, TheReportDownloadIsPlansReportHtml) {
  {  // a study drawn first, in another session: the report's pictures must not depend on it
    const std::string study = NewSession();
    ASSERT_EQ(Post("/api/tradeoff", R"({"sensors": [{"name": "fine", "position_std": 2, "orientation_std_deg": 2, "along_axis_std": 2, "sensing_time_s": 0.8}], "budget": "300", "validation_samples": 100})", study).first, 200);
    ASSERT_EQ(Wait(study)["state"], "done");
  }
  const std::string session = NewSession();
  const std::vector<std::string> sets = {"planner.budget=300", "plan.top=1", "plan.validation_samples=2000",
                                         "plan.refine=false", "plan.tie_break=none"};
  for (const std::string& set : sets) {
    const Json body = {{"key", set.substr(0, set.find('='))}, {"value", set.substr(set.find('=') + 1)}};
    ASSERT_EQ(Post("/api/set", body.dump(), session).first, 200) << set;
  }
  EXPECT_EQ(Get("/api/download/report.html", session).first, 404) << "no plan yet";
  ASSERT_EQ(Post("/api/plan", "{}", session).first, 200);
  ASSERT_EQ(Wait(session)["state"], "done");
  const auto [got, served] = Get("/api/download/report.html", session);
  ASSERT_EQ(got, 200);

  const std::string config = kSource + "/configs/default.yaml";
  const fs::path out = tmp_ / "cli";
  std::string command = std::string(PUSHGRASP_CLI) + " plan " + config;
  for (const std::string& set : sets) command += " --set " + set;
  const std::string flags = " --out " + out.string() + " --threads 2";
  ASSERT_EQ(std::system((command + flags + " > /dev/null 2>&1").c_str()), 0) << command;
  std::ifstream file(out / "report.html");
  std::string expected((std::istreambuf_iterator<char>(file)), {});
  file.close();
  fs::remove_all(out);
  for (std::size_t at; (at = expected.find(flags)) != std::string::npos;) expected.erase(at, flags.size());
  for (std::size_t at; (at = expected.find(config)) != std::string::npos;) expected.replace(at, config.size(), "default.yaml");
  EXPECT_EQ(served.size(), expected.size());
  EXPECT_TRUE(served == expected) << "the served report differs from plan --out's beyond the scenario's name";
}

// The sensing study is `tradeoff --sensors`'s library call: the same levels and recommendation; a
// bad sensor gets the sensors file's message at the field it names.
TEST_F(ServeTest, TheSensingStudyIsTradeoffsLibraryCall) {
  const std::string session = NewSession();
  const std::string sensors = R"("sensors": [
      {"name": "camera", "position_std": 4, "orientation_std_deg": 3, "along_axis_std": 4, "sensing_time_s": 0.2},
      {"name": "probe", "position_std": 1, "orientation_std_deg": 1, "along_axis_std": 1, "sensing_time_s": 2}])";
  const auto [status, job] = Post("/api/tradeoff", "{" + sensors + R"(, "pick_time_s": 1.5, "retry_time_s": 1, "budget": "300", "validation_samples": 100})", session);
  ASSERT_EQ(status, 200) << job.dump();
  const Json done = Wait(session);
  ASSERT_EQ(done["state"], "done") << done.dump();

  Scenario scenario = LoadScenario(kSource + "/configs/default.yaml");
  scenario.path = "default.yaml";
  const std::vector<Candidate> candidates = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  TradeoffOptions options;
  options.rank = scenario.planner;
  options.rank.budget = 300;
  options.validation_samples = 100;
  options.refine = scenario.refine;
  options.seed = scenario.evaluation.seed;
  const SensorsFile file{{{"camera", 4, 3, 4, 0.2}, {"probe", 1, 1, 1, 2}}, 1.5, 1};
  const TradeoffSetup setup{static_cast<int>(candidates.size()), "the config's candidates settings", "sensors.yaml", {}, {},
                            1.5, 1, false, ScaleAxis::kRay, options.rank.epsilon, options.rank.delta, 300};
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const TradeoffResult result = RunTradeoff(scene, SensorLevels(scenario.uncertainty, file), candidates, std::nullopt, options,
                                            {.threads = 2}, TargetQueries{{}, ScaleAxis::kRay, scenario.uncertainty});
  const Json expected = Json::parse(TradeoffJson(scenario, options, setup, result).dump());
  EXPECT_EQ(done["result"]["levels"], expected["levels"]);
  EXPECT_EQ(done["result"]["fixed"], expected["fixed"]);
  const std::string recommendation = TradeoffRecommendation(TradeoffReportOf(scenario, options, setup, result, {}));
  EXPECT_EQ(done["recommendation"], recommendation);
  EXPECT_EQ(recommendation.rfind("Choose ", 0), 0u) << recommendation;

  const auto [json_status, json] = Get("/api/download/tradeoff.json", session);
  EXPECT_EQ(json_status, 200);
  EXPECT_EQ(Json::parse(json)["levels"], expected["levels"]);
  const auto [html_status, html] = Get("/api/download/tradeoff.html", session);
  EXPECT_EQ(html_status, 200);
  EXPECT_NE(html.find("<h2>Frontier</h2>"), std::string::npos);
  const auto [svg_status, svg] = Get("/api/download/tradeoff_frontier.svg", session);
  EXPECT_EQ(svg_status, 200);
  EXPECT_NE(svg.find("<svg"), std::string::npos);

  const auto [refused, why] = Post("/api/tradeoff", "{" + std::string(R"("sensors": [{"name": "camera", "position_std": 4, "orientation_std_deg": 3, "along_axis_std": 4},
      {"name": "probe", "position_std": -1, "orientation_std_deg": 1, "along_axis_std": 1}]})"), session);
  EXPECT_EQ(refused, 400);
  EXPECT_EQ(why["field"], "sensors[1].position_std") << why.dump();
  EXPECT_EQ(why["error"].get<std::string>().rfind("sensors.yaml:", 0), 0u) << why.dump();
  const auto [budget, too_small] = Post("/api/tradeoff", "{" + sensors + R"(, "budget": "0"})", session);
  EXPECT_EQ(budget, 400);
  EXPECT_EQ(too_small["field"], "budget");
  EXPECT_EQ(too_small["error"], "--budget 0: must be an integer from 1 to 9223372036854775807");
  // Cancellable like the other jobs.
  ASSERT_EQ(Post("/api/tradeoff", "{" + sensors + R"(, "budget": 100000000, "validation_samples": 100000000})", session).first, 200);
  EXPECT_EQ(Post("/api/evaluate", R"({"grasp": {"center": [75, 30], "angle_deg": 0, "opening": 180}, "replace": true})", session).first, 409)
      << "a click replaces no sensing study";
  EXPECT_EQ(Post("/api/cancel", "{}", session).first, 200);
  EXPECT_EQ(Wait(session)["state"], "cancelled");
  EXPECT_TRUE(StrayFiles().empty());
}

TEST_F(ServeTest, APortInUseIsAnInputErrorNamingIt) {
  ServerOptions options;
  options.port = server_->Port();
  try {
    Server second(options);
    ADD_FAILURE() << "a second server took port " << options.port;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--port " + std::to_string(options.port)), std::string::npos) << e.what();
  }
  EXPECT_TRUE(StillServing());
}

TEST(ServeHost, ANonLoopbackHostNeedsAllowRemote) {
  EXPECT_TRUE(IsLoopback("127.0.0.1"));
  EXPECT_TRUE(IsLoopback("127.1.2.3"));
  EXPECT_TRUE(IsLoopback("::1"));
  EXPECT_TRUE(IsLoopback("localhost"));
  EXPECT_FALSE(IsLoopback("0.0.0.0"));
  EXPECT_FALSE(IsLoopback("192.168.1.2"));
  EXPECT_FALSE(IsLoopback("example.org"));
  ServerOptions options;
  options.host = "0.0.0.0";
  options.port = 0;
  try {
    Server server(options);
    ADD_FAILURE() << "0.0.0.0 accepted without allow_remote";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--allow-remote"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pushgrasp::serve
