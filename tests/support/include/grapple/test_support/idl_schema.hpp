// The structs of idl/grapple.idl read as text (the wire's own declaration, independent of the
// C++ field lists), for the schema-once tests of the monitor and the logger.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace grapple::test_support {

struct IdlStruct {
  std::vector<std::string> fields;             // in declaration order
  std::map<std::string, std::string> type_of;  // member -> IDL type ("Pose", "double", ...)
};

// Every "struct Name { type member; ... };" of the file, comments stripped.
std::map<std::string, IdlStruct> readIdl(const std::string& path);

// The msg:: struct of an IDL struct ("SampleHeader" -> "Header", else the same name).
std::string msgStructName(const std::string& idl_struct);

}  // namespace grapple::test_support
