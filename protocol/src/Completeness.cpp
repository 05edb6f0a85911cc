#include "cfddem/protocol/Completeness.hpp"

#include <google/protobuf/descriptor.h>

#include "cfddem/common/Strings.hpp"
#include "cfddem/protocol/ProtocolError.hpp"

namespace cfddem::protocol {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

void walk(const Message& m, const std::string& prefix, std::vector<std::string>& out) {
  const auto* d = m.GetDescriptor();
  const auto* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    if (f->is_repeated()) {
      if (f->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) continue;
      const int n = r->FieldSize(m, f);
      for (int k = 0; k < n; ++k) walk(r->GetRepeatedMessage(m, f, k), strformat("%s[%d]", path.c_str(), k), out);
      continue;
    }
    if (f->real_containing_oneof() != nullptr) {
      if (r->HasField(m, f) && f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) walk(r->GetMessage(m, f), path, out);
      continue;
    }
    if (!f->has_presence()) continue;
    if (!r->HasField(m, f)) {
      out.push_back(path);
      continue;
    }
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) walk(r->GetMessage(m, f), path, out);
  }
}

}  // namespace

std::vector<std::string> missingFields(const Message& message, const std::string& prefix) {
  std::vector<std::string> out;
  walk(message, prefix, out);
  return out;
}

void requireComplete(const Message& message) {
  const auto missing = missingFields(message, "");
  if (missing.empty()) return;
  throw ServiceError(pb::ERROR_CODE_INVALID_ARGUMENT,
                     strformat("%s is incomplete: %s %s missing (the orchestrator's config factory sends "
                               "every value explicitly)",
                               message.GetDescriptor()->name().c_str(), join(missing, ", ").c_str(), missing.size() == 1 ? "is" : "are"));
}

}  // namespace cfddem::protocol
