#pragma once

namespace react::dds {

// Registers the TypeObjects of every react::msg type (fastddsgen -typeobject) with Fast DDS, so
// that tools can discover the types at run time. Idempotent and thread-safe.
void register_type_objects();

}  // namespace react::dds
