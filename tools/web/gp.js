// The GP mapping's posterior at a latent point, as lib/infer/predictive.cpp computes it:
//   mean(x) = k(x, U) W,   var(x) = k(x, x) - k(x, U) Q k(U, x),
// from what `tclvm explore` exported (U: the inducing inputs for FITC, the training latent
// points for the exact GP; W, Q from GpMapping::posterior), then the normalisation undone
// (Y_raw = Y / scale + bias, lib/model/latent_variable_model.h).
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.gp = (function () {
  'use strict';

  function squaredDistance(x, z) {
    let r2 = 0;
    for (let d = 0; d < x.length; ++d) r2 += (x[d] - z[d]) * (x[d] - z[d]);
    return r2;
  }

  function dot(x, z) {
    let s = 0;
    for (let d = 0; d < x.length; ++d) s += x[d] * z[d];
    return s;
  }

  // k(x, z) of one summed part between distinct points: GPmat's white convention puts
  // white noise on the diagonal only, never in a cross block (covariance.h).
  function crossPart(part, x, z) {
    const p = part.params;
    switch (part.kind) {
      case 'rbf': return p.variance * Math.exp(-0.5 * p.inverse_width * squaredDistance(x, z));
      case 'bias': return p.variance;
      case 'white': return 0;
      case 'linear': return p.variance * dot(x, z);
      default: throw new Error("kernel part '" + part.kind + "' is not one the page evaluates");
    }
  }

  function diagPart(part, x) {
    const p = part.params;
    switch (part.kind) {
      case 'rbf': case 'bias': case 'white': return p.variance;
      case 'linear': return p.variance * dot(x, x);
      default: throw new Error("kernel part '" + part.kind + "' is not one the page evaluates");
    }
  }

  // k(x, U): one value per row of U.
  function cross(kernel, x, U) {
    const k = new Float64Array(U.length);
    for (let m = 0; m < U.length; ++m) {
      let s = 0;
      for (const part of kernel) s += crossPart(part, x, U[m]);
      k[m] = s;
    }
    return k;
  }

  function diag(kernel, x) {
    let s = 0;
    for (const part of kernel) s += diagPart(part, x);
    return s;
  }

  // The variance of f at x (without the observation noise); cheaper than predict() for
  // the background, which needs no mean.
  function variance(post, x) {
    const k = cross(post.kernel, x, post.U);
    let kQk = 0;
    for (let i = 0; i < k.length; ++i) {
      const row = post.Q[i];
      let s = 0;
      for (let j = 0; j < k.length; ++j) s += row[j] * k[j];
      kQk += k[i] * s;
    }
    return diag(post.kernel, x) - kQk;
  }

  // Posterior mean in original units (the 59-dim pose) and variance of f at x.
  function predict(post, x) {
    if (x.length !== post.U[0].length)
      throw new Error('latent point has ' + x.length + ' coordinates, the model ' + post.U[0].length);
    const k = cross(post.kernel, x, post.U);
    const D = post.W[0].length;
    const mean = new Array(D).fill(0);
    for (let m = 0; m < k.length; ++m) {
      const w = post.W[m];
      for (let d = 0; d < D; ++d) mean[d] += k[m] * w[d];
    }
    for (let d = 0; d < D; ++d) mean[d] = mean[d] / post.scale[d] + post.bias[d];
    return { mean: mean, variance: variance(post, x) };
  }

  return { cross, diag, variance, predict };
})();
