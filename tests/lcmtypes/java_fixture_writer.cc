// Writes the known message of every type, encoded by the C++ side, for the Java cross-checks:
//   lcmtypes_java_fixture DIR
// DIR/<type>.bin holds the encoding; DIR/manifest.txt one line per type: "<type> <hash> <bytes>",
// with the hash as a signed decimal (what Java's LCM_FINGERPRINT reads).

#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>

#include "tests/support/known_messages.h"

namespace {

template <class T>
bool Write(const std::string& dir, const T& message, std::ofstream& manifest) {
  const std::vector<uint8_t> bytes = hbmpc::wire::testing::Encode(message);
  const std::string name = T::getTypeName();
  std::ofstream out(dir + "/" + name + ".bin", std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  manifest << name << " " << T::getHash() << " " << bytes.size() << "\n";
  return out.good() && !bytes.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: lcmtypes_java_fixture DIR\n";
    return 2;
  }
  namespace known = hbmpc::wire::testing;
  const std::string dir = argv[1];
  std::ofstream manifest(dir + "/manifest.txt", std::ios::trunc);
  const bool ok = Write(dir, known::KnownRobotState(), manifest) &&
                  Write(dir, known::KnownPlan(), manifest) &&
                  Write(dir, known::KnownEpisodeCommand(), manifest) &&
                  Write(dir, known::KnownEpisodeStatus(), manifest) &&
                  Write(dir, known::KnownPlannerStatus(), manifest) &&
                  Write(dir, known::KnownHeartbeat(), manifest) &&
                  Write(dir, known::KnownRunMetadata(), manifest) &&
                  Write(dir, known::KnownDisturbance(), manifest) &&
                  Write(dir, known::KnownRobotSensors(), manifest);
  manifest.close();
  if (!ok || !manifest) {
    std::cerr << "lcmtypes_java_fixture: cannot write into " << dir << "\n";
    return 1;
  }
  return 0;
}
