#include "XdmfCheck.hpp"

#include <filesystem>
#include <regex>
#include <sstream>

#include "TestSupport.hpp"
#include "cfddem/common/Hdf5File.hpp"

namespace cfddem::test {

std::vector<std::string> checkXdmf(const std::string& xdmfPath, int* items) {
  std::vector<std::string> problems;
  const std::string text = slurp(xdmfPath);
  if (text.find("<Xdmf") == std::string::npos) return {xdmfPath + ": not an XDMF document"};
  const std::regex item(R"re(<DataItem\s+Dimensions="([0-9 ]+)"[^>]*Format="HDF"[^>]*>([^<:]+):([^<]+)</DataItem>)re");
  const std::string dir = std::filesystem::path(xdmfPath).parent_path().string();
  int n = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it) {
    ++n;
    const std::string dims = (*it)[1], file = (*it)[2], path = (*it)[3];
    std::vector<uint64_t> declared;
    std::istringstream ds(dims);
    uint64_t v;
    while (ds >> v) declared.push_back(v);
    try {
      Hdf5File f(dir + "/" + file, Hdf5File::Mode::ReadOnly);
      if (!f.exists(path)) {
        problems.push_back(file + ":" + path + " does not exist");
        continue;
      }
      if (f.shape(path) != declared) problems.push_back(file + ":" + path + " has another shape than declared (" + dims + ")");
    } catch (const std::exception& e) {
      problems.push_back(e.what());
    }
  }
  if (items) *items = n;
  if (n == 0) problems.push_back(xdmfPath + ": no HDF DataItem found");
  return problems;
}

}  // namespace cfddem::test
