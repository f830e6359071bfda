// `--field a.b.c` selection: a dotted path into a sample's JSON, array elements by index
// (`q_rad.2`, `robot.base_pose_I.orientation.0`).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "grapple/monitor/json.hpp"

namespace grapple::monitor {

class FieldError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FieldPath {
 public:
  // Splits "a.b.2" at dots. Throws FieldError on an empty path or an empty component ("a..b").
  static FieldPath parse(std::string_view text);

  const std::vector<std::string>& parts() const { return parts_; }
  const std::string& text() const { return text_; }

  // The selected sub-value. Throws FieldError: an unknown key names it and lists the keys
  // available at that level; an index past the end names the array and its size; a component
  // below a scalar says so. [allocates: the returned copy]
  Json select(const Json& value) const;

  // Checks the path against a type's default sample (empty sequences): the same errors as
  // select(), except that an index into an empty array is accepted (its size is unknown until
  // data arrives). Lets the CLI reject a bad --field before waiting for a writer.
  void validate(const Json& default_sample) const;

 private:
  std::vector<std::string> parts_;
  std::string text_;
};

}  // namespace grapple::monitor
