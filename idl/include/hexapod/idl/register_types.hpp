#pragma once
// TypeObjects of every type in idl/*.idl (target hexapod::idl_types). After registerAllTypes(),
// eprosima::fastrtps::types::TypeObjectFactory knows each type by its scoped name
// ("hexapod::msg::SensorLengths"), complete and minimal. Only programs that describe types at
// run time call it (the recorder, tests): a registered type makes Fast DDS log DYN_TYPES
// warnings when its topics match, which the loop services must not do. Safe to call twice.
namespace hexapod::idl {
void registerAllTypes();
}
