#pragma once
/// @file
/// Typed ids for values that cross module boundaries (house rule 6).

#include <cstdint>
#include <functional>
#include <ostream>

namespace declutter {

/// A strongly typed integer id; `Tag` distinguishes kinds of ids at compile time.
template <typename Tag>
class TypedId {
 public:
  constexpr TypedId() = default;
  constexpr explicit TypedId(std::int32_t value) : value_(value) {}
  constexpr std::int32_t value() const { return value_; }
  constexpr bool valid() const { return value_ >= 0; }
  friend constexpr bool operator==(TypedId a, TypedId b) { return a.value_ == b.value_; }
  friend constexpr bool operator!=(TypedId a, TypedId b) { return a.value_ != b.value_; }
  friend constexpr bool operator<(TypedId a, TypedId b) { return a.value_ < b.value_; }
  friend std::ostream& operator<<(std::ostream& os, TypedId id) { return os << id.value_; }

 private:
  std::int32_t value_ = -1;
};

struct ObjectIdTag {};
/// Identity of a physical object on the table: stable across the steps of an episode. In scene files
/// and ground truth it is the scene object's id; in perception it is assigned by tracking.
using ObjectId = TypedId<ObjectIdTag>;

}  // namespace declutter

template <typename Tag>
struct std::hash<declutter::TypedId<Tag>> {
  std::size_t operator()(declutter::TypedId<Tag> id) const { return std::hash<std::int32_t>()(id.value()); }
};
