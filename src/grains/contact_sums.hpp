#pragma once
// grains/ may include core/ only.

namespace af {

// How the contact loop sums each grain's pair forces (scene key numerics.path).
enum class ContactSums {
  list_order,   // "reference": each grain sums its full list in list order (contacts.hpp)
  pair_scatter  // "fast": each pair computed once and added to both grains (contacts_scatter.hpp)
};

}  // namespace af
