// The server's parts on their own: job ids, the result-file allowlist, the route table, the job store and
// the progress hub.
#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <thread>

#include "cubepack/server/api_routes.hpp"
#include "cubepack/server/content_type.hpp"
#include "cubepack/server/job_id.hpp"
#include "cubepack/server/job_store.hpp"
#include "cubepack/server/openapi_document.hpp"
#include "cubepack/server/progress_hub.hpp"
#include "cubepack/jobs/result_files.hpp"
#include "server_support.hpp"

namespace {

using namespace cubepack::server;
using namespace std::chrono_literals;

TEST(JobId, IsARandomVersion4Uuid) {
  std::set<std::string> ids;
  for (int i = 0; i < 1000; ++i) {
    const std::string id = newJobId();
    ASSERT_TRUE(isJobId(id)) << id;
    EXPECT_EQ(id[14], '4') << id;                                    // version 4
    EXPECT_NE(std::string("89ab").find(id[19]), std::string::npos) << id;  // RFC 4122 variant
    ids.insert(id);
  }
  EXPECT_EQ(ids.size(), 1000u);
  for (const char* bad : {"", "..", "../../etc/passwd", "3F2B8C1E-9D4A-4F6B-8A2E-1C5D7E9F0A1B",
                          "3f2b8c1e-9d4a-4f6b-8a2e-1c5d7e9f0a1", "3f2b8c1e-9d4a-4f6b-8a2e-1c5d7e9f0a1b0",
                          "3f2b8c1e_9d4a-4f6b-8a2e-1c5d7e9f0a1b", "3f2b8c1e-9d4a-4f6b-8a2e-1c5d7e9f0a/b"})
    EXPECT_FALSE(isJobId(bad)) << bad;
}

TEST(ResultFiles, OnlyTheKnownNamesWithTheirTypes) {
  for (const char* name : {"summary.json", "series.csv", "result.h5", "packing.png", "density.png", "packing.vtu",
                           "packing.pvd", "packing_0042.vtu"})
    EXPECT_TRUE(cubepack::result_file::isServed(name)) << name;
  EXPECT_EQ(contentType("summary.json"), "application/json; charset=utf-8");
  EXPECT_EQ(contentType("series.csv"), "text/csv; charset=utf-8");
  EXPECT_EQ(contentType("result.h5"), "application/x-hdf5");
  EXPECT_EQ(contentType("packing.png"), "image/png");
  EXPECT_EQ(contentType("density.png"), "image/png");
  EXPECT_EQ(contentType("packing.vtu"), "application/xml");
  EXPECT_EQ(contentType("packing.pvd"), "application/xml");
  EXPECT_EQ(contentType("packing_0042.vtu"), "application/xml");
  EXPECT_EQ(contentType("index.html"), "text/html; charset=utf-8");
  EXPECT_EQ(contentType("app.js"), "text/javascript; charset=utf-8");
  EXPECT_EQ(contentType("no-extension"), "application/octet-stream");
  for (const std::string& bad :
       std::vector<std::string>{"", ".", "..", "../job.json", "checkpoint.h5", "loose.h5", "jobs.db", "packing_42.vtu",
                                "packing_00042.vtu", "packing_abcd.vtu", "packing_0042.png", "job.json/", "JOB.JSON",
                                std::string("job.json\0.png", 13)})
    EXPECT_FALSE(cubepack::result_file::isServed(bad)) << bad;
}

TEST(ApiRoutes, MethodsOfAConcretePath) {
  using V = std::vector<std::string>;
  EXPECT_EQ(methodsFor("/api/jobs"), (V{"GET", "POST"}));
  EXPECT_EQ(methodsFor("/api/jobs/abc"), (V{"GET", "DELETE"}));
  EXPECT_EQ(methodsFor("/api/jobs/abc/files/result.h5"), V{"GET"});
  EXPECT_EQ(methodsFor("/api/jobs/abc/files/"), V{"GET"});
  EXPECT_TRUE(methodsFor("/api/jobs/abc/files").empty());
  EXPECT_TRUE(methodsFor("/api/jobs//progress").empty());
  EXPECT_TRUE(methodsFor("/api/jobs/a/b/c").empty());
}

TEST(ApiRoutes, TemplatesGiveTheRouterItsPatternsAndParameters) {
  EXPECT_EQ(pathRegex("/api/openapi.json"), "/api/openapi\\.json");
  EXPECT_EQ(pathRegex("/api/jobs/{id}/files/{name}"), "/api/jobs/([^/]+)/files/([^/]+)");
  EXPECT_EQ(pathParameterNames("/api/jobs/{id}/files/{name}"), (std::vector<std::string>{"id", "name"}));
  EXPECT_TRUE(pathParameterNames("/api/jobs").empty());
  std::set<std::string> ids;
  for (const auto& route : apiRoutes()) {
    EXPECT_TRUE(ids.insert(route.operation_id).second) << route.operation_id;
    EXPECT_TRUE(route.operation.contains("responses")) << route.operation_id;
  }
}

TEST(OpenApi, FileNamePatternIsMadeFromTheServedNames) {
  const std::regex pattern(cubepack::server::openapi::resultFileNameSchema()["pattern"].get<std::string>());
  for (const auto& name : cubepack::result_file::servedNames()) EXPECT_TRUE(std::regex_match(name, pattern)) << name;
  EXPECT_TRUE(std::regex_match(cubepack::result_file::snapshotName(42, "vtu"), pattern));
  for (const char* bad : {"checkpoint.h5", "loose.h5", "jobs.db", "packing_42.vtu", "jobXjson", "packing_0042.png"})
    EXPECT_FALSE(std::regex_match(std::string(bad), pattern)) << bad;
}

TEST(JobStore, KeepsJobsAcrossReopeningInSubmissionOrder) {
  const auto dir = server_support::freshFolder("cubepack-job-store");
  std::vector<std::string> ids;
  {
    JobStore store(dir / "jobs.db");
    for (int i = 0; i < 3; ++i) {
      JobRecord job;
      job.id = newJobId();
      job.name = "job" + std::to_string(i);
      job.job_json = R"({"name": "x"})";
      job.created_at = "2026-12-13T21:04:05Z";
      store.insert(job);
      ids.push_back(job.id);
    }
    store.setStatus(ids[0], JobStatus::Running);
    cubepack::JobProgress p;
    p.phase = "vibrate";
    p.fraction = 0.5;
    p.time = 0.25;
    p.density = 0.7;
    p.records = 12;
    store.setProgress(ids[0], p);
    store.setStatus(ids[2], JobStatus::Failed, "it broke");
  }
  JobStore store(dir / "jobs.db");
  const auto all = store.all();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].id, ids[2]);  // newest first
  EXPECT_EQ(all[2].id, ids[0]);
  const auto running = store.find(ids[0]);
  ASSERT_TRUE(running);
  EXPECT_EQ(running->status, JobStatus::Running);
  EXPECT_TRUE(running->started_at.has_value());
  EXPECT_FALSE(running->finished_at.has_value());
  EXPECT_EQ(running->progress.phase, "vibrate");
  EXPECT_EQ(running->progress.density, 0.7);
  EXPECT_FALSE(running->progress.mean_cn.has_value());
  EXPECT_EQ(running->progress.records, 12);
  const auto failed = store.find(ids[2]);
  EXPECT_EQ(failed->error, "it broke");
  EXPECT_TRUE(failed->finished_at.has_value());
  EXPECT_EQ(store.withStatus(JobStatus::Queued).size(), 1u);
  EXPECT_FALSE(store.find(newJobId()).has_value());
  std::filesystem::remove_all(dir);
}

TEST(ProgressHub, EveryWatcherGetsEveryRecordOnceFromItsPosition) {
  ProgressHub hub;
  auto channel = hub.open("job");
  channel->publish(0, "r0");
  channel->publish(1, "r1");
  channel->publish(1, "r1 again");  // replayed on resume: ignored
  channel->publish(3, "r3");        // out of order: ignored
  auto late = hub.find("job");
  ASSERT_EQ(late, channel);
  auto from_start = late->waitFrom(0, 0ms);
  EXPECT_EQ(from_start.records, (std::vector<std::string>{"r0", "r1"}));
  EXPECT_FALSE(from_start.closed);

  std::thread waiter([&] {
    const auto batch = channel->waitFrom(2, 10s);  // woken by the next record, not by the timeout
    EXPECT_EQ(batch.records, std::vector<std::string>{"r2"});
  });
  channel->publish(2, "r2");
  waiter.join();

  hub.close("job", "done");
  EXPECT_EQ(hub.find("job"), nullptr);
  const auto end = channel->waitFrom(3, 10s);
  EXPECT_TRUE(end.closed);
  EXPECT_TRUE(end.records.empty());
  EXPECT_EQ(end.end_status, "done");
  EXPECT_EQ(channel->waitFrom(1, 0ms).records.size(), 2u);  // a watcher holding it still reads it all
}

}  // namespace
