// The provenance block of every file hopslope writes (hopslope/commands.hpp). Alone in its
// file: HOPSLOPE_COMMIT (the build's commit, set when CMake configures) changes with every
// commit and recompiles only this file.
#include <unistd.h>

#include <ctime>

#include "hopslope/commands.hpp"

namespace hopslope::cli {

nlohmann::json build_provenance(const std::string& schema) {
  return {{"schema", schema}, {"hopslope_version", HOPSLOPE_VERSION}, {"commit", HOPSLOPE_COMMIT}};
}

nlohmann::json provenance_json(const CommonArgs& c, const std::string& schema) {
  char date[32] = "unknown";
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  if (gmtime_r(&now, &utc) != nullptr) std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", &utc);
  char host[256] = "";
  if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return {{"schema", schema},    {"hopslope_version", HOPSLOPE_VERSION}, {"commit", HOPSLOPE_COMMIT},
          {"date_utc", date},    {"host", host},                         {"command", c.argv}};
}

}  // namespace hopslope::cli
