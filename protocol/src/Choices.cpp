#include "cfddem/protocol/Choices.hpp"

#include <cctype>

#include <google/protobuf/descriptor.h>

namespace cfddem::protocol {
namespace {
/// "SAMPLING_KIND_" from the UNSPECIFIED value's name.
std::string prefixOf(const google::protobuf::EnumDescriptor* d) {
  const std::string zero = d->FindValueByNumber(0)->name();
  const std::string tail = "UNSPECIFIED";
  return zero.size() > tail.size() ? zero.substr(0, zero.size() - tail.size()) : "";
}
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
}  // namespace

std::vector<std::string> choiceSpellings(const google::protobuf::EnumDescriptor* d) {
  const std::string prefix = prefixOf(d);
  std::vector<std::string> out;
  for (int i = 0; i < d->value_count(); ++i)
    if (d->value(i)->number() != 0) out.push_back(lower(d->value(i)->name().substr(prefix.size())));
  return out;
}

int choiceValue(const google::protobuf::EnumDescriptor* d, const std::string& spelling) {
  const std::string prefix = prefixOf(d);
  for (int i = 0; i < d->value_count(); ++i)
    if (d->value(i)->number() != 0 && lower(d->value(i)->name().substr(prefix.size())) == spelling)
      return d->value(i)->number();
  return -1;
}

std::string choiceSpelling(const google::protobuf::EnumDescriptor* d, int value) {
  const auto* v = d->FindValueByNumber(value);
  if (v == nullptr || value == 0) return "";
  return lower(v->name().substr(prefixOf(d).size()));
}

}  // namespace cfddem::protocol
