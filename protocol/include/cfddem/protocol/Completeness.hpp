#pragma once
// Every value a service needs arrives in its Configure message; the orchestrator's config
// factory fills all of them (defaults included), and a service refuses a message that lacks
// one rather than guessing. Scalars of the setup messages are proto3 `optional`, so their
// presence is on the wire; sub-messages always have presence. This walks a message by
// reflection and lists what is absent.
#include <string>
#include <vector>

#include <google/protobuf/message.h>

namespace cfddem::protocol {

/// Dotted paths (from `prefix`) of every field with presence that is not set: optional
/// scalars, enums, strings and singular sub-messages, recursively through the set
/// sub-messages and the elements of repeated sub-messages. Members of a oneof are exempt
/// (a oneof is a choice, not a requirement); repeated fields may be empty.
std::vector<std::string> missingFields(const google::protobuf::Message& message, const std::string& prefix);

/// Throws ServiceError(INVALID_ARGUMENT) naming every missing field, e.g.
/// "Configure is incomplete: fluid.kernel.bandwidth, fluid.drag.law are missing".
void requireComplete(const google::protobuf::Message& message);

}  // namespace cfddem::protocol
