#include "ctxmap/perception/promptable_model.hpp"

namespace ctxmap::perception {

// Out of line so the vtables live in one translation unit.
PromptableModel::Embedding::~Embedding() = default;
PromptableModel::~PromptableModel() = default;

}  // namespace ctxmap::perception
