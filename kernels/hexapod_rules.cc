#include "kernels/hexapod_rules.h"

#include <cmath>
#include <string>

#include "kernels/hexapod_cpg.h"

namespace ganglion::kernels {

std::string_view hexapod_rule_name(HexapodRuleKind kind) {
  switch (kind) {
    case HexapodRuleKind::kLiteral: return "literal";
    case HexapodRuleKind::kPaper: return "paper";
    case HexapodRuleKind::kImproved: return "improved";
  }
  return "?";
}

HexapodRuleKind parse_hexapod_rule(std::string_view name) {
  if (name == "literal") return HexapodRuleKind::kLiteral;
  if (name == "paper") return HexapodRuleKind::kPaper;
  if (name == "improved") return HexapodRuleKind::kImproved;
  throw ConfigError("hexapod", "rule", "unknown rule '" + std::string(name) + "' (known: literal, paper, improved)");
}

void validate(const HexapodRuleParams& p, std::string_view where) {
  const std::string w(where);
  if (!std::isfinite(p.learning_rate) || p.learning_rate <= 0.0) {
    throw ConfigError(w, "learning_rate", "must be finite and > 0, got " + std::to_string(p.learning_rate));
  }
  if (!std::isfinite(p.weight_min) || !std::isfinite(p.weight_max) || p.weight_min >= p.weight_max) {
    throw ConfigError(w, "weight_min", "clip range [" + std::to_string(p.weight_min) + ", " +
                                           std::to_string(p.weight_max) + "] must be finite with min < max");
  }
  if (!std::isfinite(p.lost_three_legs_fired)) throw ConfigError(w, "lost_three_legs_fired", "must be finite");
  if (!std::isfinite(p.empty_unfired)) throw ConfigError(w, "empty_unfired", "must be finite");
  if (!std::isfinite(p.few_legs_unfired)) throw ConfigError(w, "few_legs_unfired", "must be finite");
}

void set_hexapod_rule(runtime::NetworkBuilder& b, const HexapodCpg& cpg, HexapodRuleKind kind, HexapodRuleParams p) {
  p.reward = cpg.reward;
  p.reward_unfired = cpg.reward_unfired;
  p.lost_legs = cpg.lost_legs;
  p.legs_moved = cpg.legs_moved;
  for (ProjectionId projection : cpg.plastic()) {
    switch (kind) {
      case HexapodRuleKind::kLiteral: b.set_learning_rule<HexapodLiteralRule>(projection, p); break;
      case HexapodRuleKind::kPaper: b.set_learning_rule<HexapodPaperRule>(projection, p); break;
      case HexapodRuleKind::kImproved: b.set_learning_rule<HexapodImprovedRule>(projection, p); break;
    }
  }
}

}  // namespace ganglion::kernels
