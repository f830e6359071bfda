// The schema written once (issue 12): every field of every IDL struct (idl/grapple.idl, read
// here as text: the wire's own declaration, independent of the C++ lists) is in the field list
// the JSON is generated from (grapple/bus/fields.hpp via monitor::fieldNames), in the same
// order, and in the JSON of a sample of every topic, nested structs included. The logger's
// views are checked against the same IDL in tests/participants/logger (LogStore.Views*).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "grapple/monitor/json.hpp"
#include "grapple/monitor/topic_table.hpp"
#include "grapple/test_support/idl_schema.hpp"

namespace gm = grapple::monitor;

namespace {

using grapple::test_support::IdlStruct;
using grapple::test_support::msgStructName;

std::map<std::string, IdlStruct> readIdl() {
  return grapple::test_support::readIdl(std::string(GRAPPLE_SOURCE_DIR) + "/idl/grapple.idl");
}

// Every IDL member of `idl_struct` is a key of j, recursively into members of struct type.
void expectKeys(const std::map<std::string, IdlStruct>& idl, const std::string& idl_struct, const gm::Json& j,
                const std::string& path) {
  ASSERT_TRUE(j.is_object()) << path;
  const IdlStruct& s = idl.at(idl_struct);
  ASSERT_EQ(j.size(), s.fields.size()) << path << ": " << j.dump();
  std::size_t i = 0;
  for (const auto& [key, value] : j.items()) {
    EXPECT_EQ(key, s.fields[i]) << path << ": key " << i << " in declaration order";
    ++i;
  }
  for (const std::string& f : s.fields) {
    ASSERT_TRUE(j.contains(f)) << path << "." << f << " missing from the JSON";
    const std::string& type = s.type_of.at(f);
    if (idl.count(type) > 0) expectKeys(idl, type, j[f], path + "." + f);
  }
}

}  // namespace

TEST(SchemaOnce, EveryIdlFieldIsInTheFieldListsInOrder) {
  const auto idl = readIdl();
  ASSERT_GE(idl.size(), 14u) << "the IDL parser found too few structs";
  for (const auto& [name, s] : idl) {
    const std::vector<std::string_view> listed = gm::fieldNames("grapple::msg::" + msgStructName(name));
    ASSERT_EQ(listed.size(), s.fields.size()) << name;
    for (std::size_t i = 0; i < listed.size(); ++i) EXPECT_EQ(listed[i], s.fields[i]) << name << " field " << i;
  }
  EXPECT_THROW(gm::fieldNames("grapple::msg::Nope"), gm::IntrospectError);
}

TEST(SchemaOnce, EveryTopicsJsonHoldsEveryIdlFieldNestedOnes) {
  const auto idl = readIdl();
  for (const gm::TopicEntry& t : gm::topicTable()) {
    const std::string type(t.message_type);
    const std::string idl_struct = type.substr(type.rfind(':') + 1);
    ASSERT_TRUE(idl.count(idl_struct) > 0) << t.name << ": no IDL struct " << idl_struct;
    expectKeys(idl, idl_struct, gm::defaultSampleJson(t), std::string(t.short_name));
  }
}
