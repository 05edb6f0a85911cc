#include "CheckpointStore.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "cfddem/common/DiskFull.hpp"
#include "cfddem/common/Sha256.hpp"
#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {

namespace fs = std::filesystem;

namespace {
void syncPath(const std::string& p, bool directory) {
  const int fd = ::open(p.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
bool isWindowName(const std::string& s) {
  return !s.empty() && s.size() < 20 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}
}  // namespace

CheckpointStore::CheckpointStore(std::string root) : root_(std::move(root)) {
  guardSpace(root_, [&] { return fs::create_directories(root_); });
}

std::string CheckpointStore::pathFor(uint64_t window) const { return root_ + "/" + std::to_string(window); }

std::string CheckpointStore::beginTemp(uint64_t window) {
  const std::string tmp = root_ + "/.tmp-" + std::to_string(window) + "-" + std::to_string(::getpid());
  fs::remove_all(tmp);
  guardSpace(tmp, [&] { return fs::create_directories(tmp); });
  return tmp;
}

void CheckpointStore::commit(const std::string& tempDir, const std::string& finalDir, nlohmann::json manifest,
                             const std::vector<std::string>& files) {
  nlohmann::json sums = nlohmann::json::object();
  for (const auto& f : files) {
    const std::string p = tempDir + "/" + f;
    syncPath(p, false);
    sums[f] = sha256File(p);
  }
  manifest["files"] = sums;
  const std::string mpath = tempDir + "/manifest.json";
  writeFile(mpath, manifest.dump(2) + "\n");
  syncPath(mpath, false);
  syncPath(tempDir, true);
  guardSpace(finalDir, [&] {
    if (fs::exists(finalDir)) {
      // Replace atomically enough: move the old one aside first, then drop it.
      const std::string old = finalDir + ".old-" + std::to_string(::getpid());
      fs::remove_all(old);
      fs::rename(finalDir, old);
      fs::rename(tempDir, finalDir);
      fs::remove_all(old);
    } else {
      fs::rename(tempDir, finalDir);
    }
  });
  syncPath(fs::path(finalDir).parent_path().string(), true);
}

std::vector<uint64_t> CheckpointStore::windows() const {
  std::vector<uint64_t> out;
  if (!fs::exists(root_)) return out;
  for (const auto& e : fs::directory_iterator(root_)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && isWindowName(name)) out.push_back(std::stoull(name));
  }
  std::sort(out.begin(), out.end());
  return out;
}

CheckpointInfo CheckpointStore::verify(const std::string& path) {
  const std::string mpath = path + "/manifest.json";
  if (!fs::exists(mpath)) throw CheckpointError(path + ": no manifest.json (incomplete checkpoint)");
  CheckpointInfo info;
  info.path = path;
  try {
    info.manifest = nlohmann::json::parse(readFile(mpath));
    if (info.manifest.value("format", "") != "cfddem-checkpoint")
      throw CheckpointError(mpath + ": not a cfddem checkpoint manifest");
    info.window = info.manifest.at("window").get<uint64_t>();
    for (auto& [name, sum] : info.manifest.at("files").items()) {
      const std::string f = path + "/" + name;
      if (!fs::exists(f)) throw CheckpointError(path + ": file '" + name + "' listed in the manifest is missing");
      const std::string actual = sha256File(f);
      if (actual != sum.get<std::string>())
        throw CheckpointError(strformat("%s: checksum of '%s' is %s, the manifest says %s", path.c_str(), name.c_str(),
                                        actual.c_str(), sum.get<std::string>().c_str()));
    }
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(mpath + ": unreadable manifest: " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const CheckpointError*>(&e)) throw;
    throw CheckpointError(path + ": " + e.what());
  }
  return info;
}

std::optional<CheckpointInfo> CheckpointStore::newestValid(std::vector<std::string>& warnings) const {
  auto ws = windows();
  for (auto it = ws.rbegin(); it != ws.rend(); ++it) {
    try {
      return verify(pathFor(*it));
    } catch (const CheckpointError& e) {
      warnings.push_back(std::string("skipping checkpoint: ") + e.what());
    }
  }
  return std::nullopt;
}

void CheckpointStore::removeTemps() const {
  if (!fs::exists(root_)) return;
  for (const auto& e : fs::directory_iterator(root_)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".tmp-", 0) == 0 || name.find(".old-") != std::string::npos) fs::remove_all(e.path());
  }
}

void CheckpointStore::prune(uint32_t keep) const {
  auto ws = windows();
  if (ws.size() <= keep) return;
  for (size_t i = 0; i + keep < ws.size(); ++i) fs::remove_all(pathFor(ws[i]));
}

}  // namespace cfddem::orch
