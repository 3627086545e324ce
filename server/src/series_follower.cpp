#include "cubepack/server/series_follower.hpp"

#include <fstream>
#include <stdexcept>

#include "cubepack/io/series_csv.hpp"

namespace cubepack::server {

void SeriesFollower::poll(const std::function<void(long seq, const ProgressRecord& record)>& record) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path_, ec);
  if (ec || size == size_seen_) return;
  std::vector<ProgressRecord> rows;
  try {
    rows = readSeriesCsv(path_);
  } catch (const std::runtime_error&) {
    return;  // a row half written: read again next time
  }
  // The last row counts once its line has ended (a number cut short would still read).
  std::ifstream in(path_, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(size) - 1);
  char last = 0;
  if (!in.get(last)) return;
  if (last != '\n' && !rows.empty()) rows.pop_back();
  else size_seen_ = size;
  for (; next_ < static_cast<long>(rows.size()); ++next_) record(next_, rows[static_cast<std::size_t>(next_)]);
}

}  // namespace cubepack::server
