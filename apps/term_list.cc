#include "term_list.h"

#include <algorithm>

#include "eocal/geo/input_error.h"

namespace eocal::apps {

std::string AllTermKeys() {
  std::string keys;
  for (const geo::TermInfo& t : geo::kTerms) {
    if (!keys.empty()) keys += ',';
    keys += t.key;
  }
  return keys;
}

std::vector<geo::Term> ParseTermList(const std::vector<std::string>& keys, const std::string& option) {
  std::vector<geo::Term> terms;
  for (const std::string& key : keys) {
    const std::optional<geo::Term> t = geo::TermFromKey(key);
    if (!t) throw InputError(option + ": '" + key + "' is not a term of the sensor model (" + AllTermKeys() + ")");
    if (std::find(terms.begin(), terms.end(), *t) != terms.end()) {
      throw InputError(option + ": '" + key + "' is named twice");
    }
    terms.push_back(*t);
  }
  if (terms.empty()) throw InputError(option + ": name at least one term (" + AllTermKeys() + ")");
  return terms;
}

}  // namespace eocal::apps
