// Losses: value (mean over the batch) and gradient with respect to the
// network's output values, ready for TrainNet::d_outputs.
#pragma once

namespace s2f::nn::train {

// Softmax cross-entropy on logits z (batch x n) against target distributions
// q (batch x n, rows summing to 1: one-hot for a label, uniform for an
// outlier): L = -(1/batch) sum_b sum_i q_bi log softmax(z_b)_i.
// dz = (softmax(z) - q) / batch. Returns L.
double softmax_xent(const float* z, const float* q, int batch, int n, float* dz);

// Squared error: L = (1/batch) sum_b sum_i w_i (y_bi - t_bi)^2 (w null: all 1).
// dy = 2 w (y - t) / batch. Returns L.
double l2_loss(const float* y, const float* t, const float* w, int batch, int n, float* dy);

}  // namespace s2f::nn::train
