// GMRa (thesis eq. 2.21; Calinon, "Robot Programming by Demonstration", 2009): Gaussian mixture
// regression from an HMM, where the weight of state k at step t is the normalised forward
// variable of the input sequence instead of GMR's static responsibility:
//   h_k(t) = alpha_t(k) / sum_j alpha_t(j),  alpha_t(k) = (sum_j alpha_{t-1}(j) a_jk) N(x_t^I | mu_k^I, S_k^I)
// computed on the input marginals of the states only (alpha_1(k) = Pi_k N(x_1^I | ...)); then each
// state's GMR conditional m_k(x_t), S_k^c as in core/gmr.h, combined with those weights. The
// temporal order the HMM learnt thus picks the state where the inputs alone are ambiguous.
// The state weights of hmm.states play no part.
#pragma once

#include "core/gmr.h"
#include "core/hmm.h"

#include <Eigen/Core>

namespace hst::core {

// outputs for an input sequence (T x I, one sample per row, columns as options.inputs of the
// HMM's dimensions). Throws InputError for an invalid HMM, column split or input width.
GmrResult Gmra(const HiddenMarkovModel& hmm, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
               const GmrOptions& options);

}  // namespace hst::core
