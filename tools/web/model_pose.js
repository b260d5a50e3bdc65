// From latent points to skeletons, with nothing but what `tclvm explore` exported: the
// posterior mean pose (gp.js), the 59-dim vector undone (pose59.js) and forward
// kinematics (kinematics.js). No drawing here, so Node runs it in the tests.
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.modelPose = (function () {
  'use strict';

  function ModelPose(data) {
    this.data = data;
    this.fk = new tclvm.kinematics.ForwardKinematics(data.skeleton);
    this.parents = tclvm.kinematics.parents(data.skeleton);
  }

  // The pose at one latent point, its root at the origin with heading 0 (a single frame
  // has no velocity to integrate): {mean (59), variance, channels (62), joints}.
  ModelPose.prototype.at = function (x) {
    const p = tclvm.gp.predict(this.data.posterior, x);
    const channels = tclvm.pose59.toChannels(this.protocolRows([p.mean], 0), this.data.pose59)[0];
    return { mean: p.mean, variance: p.variance, channels: channels, joints: this.fk.joints(channels) };
  };

  // The motion along latent points (rows): the root moves by the predicted velocities, as
  // `tclvm simulate` integrates them (data/simulated_motion.h), from `start` ({tx, tz,
  // ry_degrees}; default the origin, heading 0). Returns joints per frame.
  ModelPose.prototype.along = function (points, start) {
    const means = points.map((x) => tclvm.gp.predict(this.data.posterior, x).mean);
    const rows = this.protocolRows(means, start ? start.ry_degrees : 0);
    return tclvm.pose59.toChannels(rows, this.data.pose59, start).map((c) => this.fk.joints(c));
  };

  // The model's rows as the protocol's vector (a heading-frame model's turned back from the
  // heading the sequence starts at, as simulate_model does).
  ModelPose.prototype.protocolRows = function (rows, startRyDegrees) {
    return this.data.pose59.frame === 'heading' ? tclvm.pose59.fromHeadingFrame(rows, startRyDegrees) : rows;
  };

  return { ModelPose };
})();
