// The Document's model specification and its edits (document.h): each edit builds the
// next request from resolvedSpec() and hands it to setSpec, which refits. No model is
// chosen here: the request only says which parts are the user's and how the rest is
// chosen (core recommendFit does the choosing).
#include "document.h"
#include "fieldcal/model/model_options.h"

#include <algorithm>

namespace fieldcal::ui {

namespace {

// Every part that is not the user's back to its default, for a request that chooses
// again (method auto): what the last fit chose is then chosen afresh, and the request
// says no more than the user did (as the command line's would: core's own function).
void freeUnfixed(ModelSpec& s) { resetUnfixedParts(s); }

// A kernel, target, tail or smoothing asks for an interpolant: a simple form the user
// fixed earlier gives way (the command line refuses the combination instead).
void allowInterpolant(ModelSpec& s) {
  if (s.form.fixed() && s.form.value != ModelForm::Interpolant) s.form = recommendedSpec().form;
}

// The request after the user fixed one part of an interpolant (`fix` sets it): the parts
// that are not the user's are chosen again around it (method auto), as the same command-
// line option would have them chosen.
template <class Fix>
ModelSpec fixingInterpolantPart(ModelSpec s, Fix&& fix) {
  freeUnfixed(s);
  allowInterpolant(s);
  fix(s);
  s.method = R2Method::Auto;
  return s;
}

}  // namespace

void Document::setSpec(const ModelSpec& spec, bool userChoice) {
  if (spec == spec_) return;
  // What cancelling this edit's fit goes back to (while the shown fit answers it).
  if (fitIsCurrent() && fitState_->request == spec_) beforeEdit_ = BeforeEdit{spec_, committedSpec(), modified_};
  if (userChoice && !modified_) committedSpec_ = spec_;  // what discarding this goes back to
  spec_ = spec;
  if (userChoice) setModified(true);
  else if (!modified_) committedSpec_ = spec_;
  emit specChanged();
  requestFit();
}

bool Document::cancelFit() {
  if (!fitJob_.running() || !fitState_ || fitState_->snapshotRevision != snapshotRevision_) return false;
  const ModelSpec back = fitState_->request;
  if (back == spec_) return false;
  spec_ = back;
  if (beforeEdit_ && beforeEdit_->spec == back) {
    committedSpec_ = beforeEdit_->committed;
    if (modified_ != beforeEdit_->modified) {
      modified_ = beforeEdit_->modified;
      emit modifiedChanged(modified_);
    }
  }
  emit specChanged();
  // The running fit is dropped when it ends; the shown one answers this request again
  // and is reused (evaluated only).
  requestFit();
  return true;
}

ModelSpec Document::resolvedSpec() const {
  if (!fitState_ || !fitState_->spec() || fitState_->snapshotRevision != snapshotRevision_) return spec_;
  ModelSpec s = *fitState_->spec();
  // The request's own parts are the user's latest word, also while their fit still runs.
  // A part the shown fit had from the user that the request no longer fixes is shown as
  // it came out, but is no longer the user's.
  auto over = [](auto& part, const auto& requested) {
    if (requested.fixed()) part = requested;
    else if (part.fixed()) part.origin = PartOrigin::Default;
  };
  over(s.form, spec_.form);
  over(s.kernel, spec_.kernel);
  over(s.target, spec_.target);
  if (spec_.tail.fixed()) s.tailInPlane = spec_.tailInPlane;
  over(s.tail, spec_.tail);
  over(s.r2, spec_.r2);
  over(s.smoothing, spec_.smoothing);
  s.method = spec_.method;
  s.rule = spec_.rule;
  s.folds = spec_.folds;
  s.foldSeed = spec_.foldSeed;
  return s;
}

void Document::setR2(double r2, bool userChoice) {
  ModelSpec s = resolvedSpec();
  // R^2 belongs to an interpolant: a simple model that was chosen gives way to the
  // default interpolant (a simple model the user fixed stays: the control is disabled).
  if (s.form.value != ModelForm::Interpolant && !s.form.fixed()) s.form = recommendedSpec().form;
  s.r2.fix(r2);
  // Nothing else is chosen: the rest of the model stays what the last fit made it.
  s.method = R2Method::Fixed;
  setSpec(s, userChoice);
}

void Document::setParameter(double value, bool userChoice) {
  if (freeParameter() == FreeParameter::R2) {
    setR2(value, userChoice);
    return;
  }
  ModelSpec s = resolvedSpec();
  if (s.form.value != ModelForm::Interpolant && !s.form.fixed()) s.form = recommendedSpec().form;
  s.smoothing.fix(std::max(value, 0.0));
  s.method = R2Method::Fixed;
  setSpec(s, userChoice);
}

void Document::setKernel(const Kernel& kernel) {
  const ModelSpec now = resolvedSpec();
  setSpec(fixingInterpolantPart(now, [&](ModelSpec& s) {
    // R^2 and lambda are in the kernel's own units (R^2 is a multiquadric's, lambda adds
    // to the kernel matrix's diagonal): a value of another kernel means nothing to this
    // one, so the new kernel starts at its own recommended values, chosen as
    // `fieldcal-cli fit --kernel K` chooses them.
    // (The kernel as it stands, chosen or not: `s` has the unfixed parts freed already.)
    if (!(now.kernel.value == kernel)) {
      const ModelSpec d = recommendedSpec();
      s.r2 = d.r2;
      s.smoothing = d.smoothing;
    }
    s.kernel.fix(kernel);
    // A tail the user fixed below what the kernel needs (r^3: linear) would make the
    // system ill-posed; raise it rather than fail the fit.
    if (s.tail.fixed() && static_cast<int>(s.tail.value) < kernel.minimumPolyDegree())
      s.tail.fix(static_cast<PolyTail>(kernel.minimumPolyDegree()));
  }));
}

void Document::setTarget(Target target) {
  setSpec(fixingInterpolantPart(resolvedSpec(), [&](ModelSpec& s) { s.target.fix(target); }));
}

void Document::setTail(PolyTail tail, bool inPlane) {
  setSpec(fixingInterpolantPart(resolvedSpec(), [&](ModelSpec& s) {
    s.tail.fix(tail);
    s.tailInPlane = inPlane && tail == PolyTail::Linear;
  }));
}

void Document::setSmoothing(double lambda) {
  setSpec(fixingInterpolantPart(resolvedSpec(), [&](ModelSpec& s) { s.smoothing.fix(lambda); }));
}

void Document::setForm(std::optional<ModelForm> form) {
  ModelSpec s = resolvedSpec();
  freeUnfixed(s);
  const ModelSpec d = recommendedSpec();
  if (!form) {
    s.form = d.form;
  } else {
    s.form.fix(*form);
    if (*form != ModelForm::Interpolant) {
      // A simple model has none of these (the command line refuses them with --model).
      s.kernel = d.kernel;
      s.target = d.target;
      s.tail = d.tail;
      s.tailInPlane = d.tailInPlane;
      s.r2 = d.r2;
      s.smoothing = d.smoothing;
    }
  }
  s.method = R2Method::Auto;
  setSpec(s);
}

void Document::selectR2(R2Method method, bool userChoice) {
  // Choosing R^2 by tracks needs tracks (the button is disabled without them).
  if (method == R2Method::Tracks && !tracks_) return;
  ModelSpec s = resolvedSpec();
  if (s.form.value != ModelForm::Interpolant && !s.form.fixed()) s.form = recommendedSpec().form;
  s.r2 = recommendedSpec().r2;
  s.method = method;
  if (method == R2Method::Auto) freeUnfixed(s);
  setSpec(s, userChoice);
}

void Document::selectModel(bool userChoice) {
  ModelSpec s = recommendedSpec();
  s.rule = spec_.rule;
  s.folds = spec_.folds;
  s.foldSeed = spec_.foldSeed;
  s.method = R2Method::Auto;
  setSpec(s, userChoice);
}

void Document::setSelectionRule(SelectionRule rule) {
  ModelSpec s = resolvedSpec();
  freeUnfixed(s);
  s.rule = rule;
  s.method = R2Method::Auto;  // the rule decides only a cross-validated choice
  setSpec(s);
}

}  // namespace fieldcal::ui
