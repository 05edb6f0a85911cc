#pragma once
#include <string>
#include <vector>

namespace cfddem::test {

/// Parses an XDMF file and checks that every DataItem refers to an existing HDF5 dataset
/// of the declared shape. Returns the problems found (empty: all good); `items` counts
/// the DataItems checked.
std::vector<std::string> checkXdmf(const std::string& xdmfPath, int* items = nullptr);

}  // namespace cfddem::test
