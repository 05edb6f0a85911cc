#pragma once

namespace cfddem {

/// Keeps freed memory in the heap instead of returning it to the kernel after every large
/// message: coupling messages of ~100 kB are allocated and freed every window, and glibc's
/// default trimming turns each of them into fresh page faults (measured: encode+decode of
/// an 88 kB envelope 140 us with the defaults, 3.5 us with this). Call once at start-up.
void tuneAllocatorForMessages();

}  // namespace cfddem
