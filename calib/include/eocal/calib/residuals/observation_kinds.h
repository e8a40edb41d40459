// The one list of the observation kinds: every switch over kinds (the
// costs' factory, the noise, the rows) is a visit of this list. Adding a
// kind: its enumerator (observation_kind.h), its header and its entry
// here (the build fails until the list has one kind per enumerator, in
// order), and a test.
#pragma once

#include <optional>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "eocal/calib/residuals/observation_kind.h"
#include "eocal/calib/residuals/angle_only_sighting.h"
#include "eocal/calib/residuals/image_observation.h"
#include "eocal/calib/residuals/ranged_sighting.h"

namespace eocal::calib {

using ObservationKinds = std::tuple<RangedSighting, AngleOnlySighting, ImageObservation>;

static_assert(
    [] {
      return []<std::size_t... I>(std::index_sequence<I...>) {
        return ((static_cast<std::size_t>(std::tuple_element_t<I, ObservationKinds>::kKind) == I) && ...);
      }(std::make_index_sequence<std::tuple_size_v<ObservationKinds>>{});
    }() && std::tuple_size_v<ObservationKinds> == static_cast<std::size_t>(ObservationKind::kCount),
    "ObservationKinds must list one kind per ObservationKind, in order");

/// f(Kind{}) for the kind `kind` names; its result.
template <typename F>
decltype(auto) VisitKind(ObservationKind kind, F&& f) {
  using First = std::tuple_element_t<0, ObservationKinds>;
  using Result = decltype(f(First{}));
  return [&]<std::size_t... I>(std::index_sequence<I...>) -> Result {
    if constexpr (std::is_void_v<Result>) {
      ((static_cast<std::size_t>(kind) == I ? (f(std::tuple_element_t<I, ObservationKinds>{}), true) : false) || ...);
    } else {
      std::optional<Result> result;
      ((static_cast<std::size_t>(kind) == I ? (result.emplace(f(std::tuple_element_t<I, ObservationKinds>{})), true)
                                            : false) ||
       ...);
      if (!result) throw std::logic_error("VisitKind: not a kind");
      return std::move(*result);
    }
  }(std::make_index_sequence<std::tuple_size_v<ObservationKinds>>{});
}

}  // namespace eocal::calib
