#include "startup_model.h"

#include <cstdio>
#include <string>

#include "document.h"

namespace fieldcal::gui {

namespace {

// `current` with the request on top. Checked before (checkModelRequest): cannot fail.
ModelSpec requested(const ModelRequest& request, const ModelSpec& current) {
  ModelSpec s = current;
  if (request.wholeModel) {
    // As Document::selectModel: every part back to its default, the selection kept.
    s = recommendedSpec();
    s.rule = current.rule;
    s.folds = current.folds;
    s.foldSeed = current.foldSeed;
  }
  (void)applyModelOptions(request.options, s);
  return s;
}

}  // namespace

bool checkModelRequest(const ModelRequest& request) {
  // The refusals depend on the options only, not on the specification they edit.
  ModelSpec probe = recommendedSpec();
  const std::string refused = applyModelOptions(request.options, probe);
  if (refused.empty()) return true;
  std::fprintf(stderr, "fieldcal: %s\n", refused.c_str());
  return false;
}

void applyModelRequestBeforeOpening(const ModelRequest& request, ui::Document& doc) {
  // R^2 by tracks needs the tracks, which open with the snapshot: set after it.
  if (!request.any() || request.byTracks()) return;
  doc.setSpec(requested(request, doc.spec()), false);
}

bool applyModelRequestAfterOpening(const ModelRequest& request, ui::Document& doc) {
  if (!request.any()) return true;
  if (request.byTracks() && !doc.tracks()) {
    std::fprintf(stderr, "fieldcal: --r2 tracks needs a tracks file (TRACKS.csv or tracks.csv beside the snapshot)\n");
    return false;
  }
  // Unexported choices a restored session brought back stay unsaved, with the request on
  // top; otherwise the request is what opening committed.
  const ModelSpec s = requested(request, doc.spec());
  if (s != doc.spec()) doc.setSpec(s, doc.isModified());
  return true;
}

}  // namespace fieldcal::gui
