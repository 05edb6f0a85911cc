#pragma once
// A setup choice travels as a protobuf enum; a case file spells it as the value's name
// without the enum's prefix, in lower case (SAMPLING_KIND_INTERPOLATE is "interpolate";
// the UNSPECIFIED value has no spelling). The config factory offers these spellings and a
// service refuses a value it does not know: one list of allowed values, the proto's.
#include <stdexcept>
#include <string>
#include <vector>

#include <google/protobuf/generated_enum_reflection.h>

#include "cfddem/common/Strings.hpp"

namespace cfddem::protocol {

std::vector<std::string> choiceSpellings(const google::protobuf::EnumDescriptor* d);
/// The value spelled `spelling`, or -1.
int choiceValue(const google::protobuf::EnumDescriptor* d, const std::string& spelling);
/// The spelling of `value`, or "" for UNSPECIFIED and values the enum does not have.
std::string choiceSpelling(const google::protobuf::EnumDescriptor* d, int value);

template <class E>
std::vector<std::string> choiceSpellings() {
  return choiceSpellings(google::protobuf::GetEnumDescriptor<E>());
}
template <class E>
std::string choiceSpelling(E value) {
  return choiceSpelling(google::protobuf::GetEnumDescriptor<E>(), static_cast<int>(value));
}
/// `value` when the enum has it (not UNSPECIFIED), else throws std::invalid_argument
/// "FIELD: unspecified or unknown value N; expected a|b".
template <class E>
E requireChoice(E value, const std::string& field) {
  if (!choiceSpelling(value).empty()) return value;
  throw std::invalid_argument(field + ": unspecified or unknown value " + std::to_string(static_cast<int>(value)) +
                              "; expected " + join(choiceSpellings<E>(), "|"));
}

}  // namespace cfddem::protocol
