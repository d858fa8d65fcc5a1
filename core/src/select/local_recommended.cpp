// The recommended fit past the dense limit (select/local_recommended.h).
#include "fieldcal/select/local_recommended.h"
#include "fieldcal/select/recommended_fit.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "fieldcal/base/errors.h"
#include "fieldcal/model/simple_models.h"
#include "select/dense_recommended.h"

namespace fieldcal {

namespace {

std::string g3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The representative subset: the members of the box at the grid's centre, or of the
// fullest box when the centre is (nearly) empty.
std::vector<std::uint32_t> representativeNodes(const LocalModel& plan, std::size_t target) {
  const std::size_t centre = localBoxIndex(plan, plan.dims[0] / 2, plan.dims[1] / 2, plan.dims[2] / 2);
  if (plan.boxes[centre].nodes.size() * 2 >= target) return plan.boxes[centre].nodes;
  std::size_t best = centre;
  for (std::size_t b = 0; b < plan.boxes.size(); ++b)
    if (plan.boxes[b].nodes.size() > plan.boxes[best].nodes.size()) best = b;
  return plan.boxes[best].nodes;
}

FitProblem subsetProblem(const LocalNodes& nodes, const std::vector<std::uint32_t>& use) {
  std::vector<Eigen::Vector3d> P, Q;
  for (std::uint32_t i : use) P.push_back(nodes.measured[i]), Q.push_back(nodes.truth[i]);
  FitProblem problem(std::move(P), std::move(Q));
  if (nodes.hasOrientations()) {
    std::vector<Eigen::Quaterniond> mq, tq;
    for (std::uint32_t i : use) mq.push_back(nodes.measuredOrientations[i]), tq.push_back(nodes.trueOrientations[i]);
    problem.setOrientations(mq, tq);
  }
  return problem;
}

}  // namespace

LocalNodes localNodesOf(const FitProblem& problem) {
  LocalNodes n;
  n.measured = problem.measured();
  n.truth = problem.truth();
  n.measuredOrientations = problem.measuredOrientations();
  n.trueOrientations = problem.trueOrientations();
  return n;
}

RecommendedFit recommendLocalFit(const LocalNodes& nodes, const ModelSpec& request, const RecommendOptions& opts,
                                 const LocalFitOptions& localOptions) {
  checkFitSize(nodes.measured.size());
  if (request.method == R2Method::Tracks)
    throw FitError("R^2 by tracks is not available for a local fit (past " + std::to_string(kDenseFitLimit) +
                   " nodes, or asked for): the tracks cross the whole site, the subset the model is chosen on does not");
  LocalFitOptions lo = localOptions;
  if (!lo.cancel) lo.cancel = opts.cancel;
  const LocalModel plan = planLocalBoxes(nodes.measured, lo);
  const std::vector<std::uint32_t> use = representativeNodes(plan, lo.targetBoxNodes);

  // The parts, resolved by the dense recommended fit of the subset (never past the limit).
  RecommendOptions sub = opts;
  sub.tracks = nullptr;
  sub.computeLoocv = false;
  const FitProblem subset = subsetProblem(nodes, use);
  RecommendedFit out = detail::recommendDenseFit(subset, request, sub);
  const ModelSpec& s = out.spec;
  const std::string how =
      request.method == R2Method::Fixed
          ? std::string("as asked")
          : "chosen (" + std::string(r2MethodName(request.method)) + ") on the " + std::to_string(use.size()) +
                " nodes of the central box and applied to every box";
  out.record.loocvRms = std::numeric_limits<double>::quiet_NaN();
  if (opts.tracks && !opts.tracks->tracks.empty())
    out.notes.push_back("the tracks were not used: a local fit's model is chosen by cross-validation on the central box");

  if (s.form.value != ModelForm::Interpolant) {
    // A simple model is one transform of all nodes: fitted to all of them.
    FitProblem all(nodes.measured, nodes.truth);
    out.fit.model = fitSimpleModel(all, s.form.value);
    out.fit.diagnostics.maxNodeResidual = out.fit.diagnostics.rmsNodeResidual = out.fit.diagnostics.rcond =
        std::numeric_limits<double>::quiet_NaN();
    const std::string note = std::string("the ") + modelFormName(s.form.value) + " model was " + how +
                             "; fitted to all " + std::to_string(nodes.measured.size()) + " nodes";
    out.notes.push_back(note);
    out.record.note = out.record.note.empty() ? note : out.record.note + "; " + note;
    return out;
  }
  const LocalFitResult fit = fitLocal(nodes, s.fitOptions(), lo);
  out.fit = fit.fit;
  const LocalModel& l = *fit.fit.model.local;
  std::string note = "local fit (partition of unity): " + std::to_string(fit.boxCount) + " boxes (" +
                     std::to_string(l.dims[0]) + " x " + std::to_string(l.dims[1]) + " x " + std::to_string(l.dims[2]) +
                     ") of " + std::to_string(fit.minBoxNodes) + " to " + std::to_string(fit.maxBoxNodes) +
                     " nodes (mean " + g3(fit.meanBoxNodes) + "), overlapping by " + g3(l.overlap) +
                     " of a cell on each side; the model's parts were " + how;
  if (nodes.measured.size() > kDenseFitLimit)
    note += " (past the dense limit of " + std::to_string(kDenseFitLimit) + " nodes)";
  out.notes.push_back(note);
  out.record.note = out.record.note.empty() ? note : out.record.note + "; " + note;
  return out;
}

}  // namespace fieldcal
