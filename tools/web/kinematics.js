// Forward kinematics of an Acclaim skeleton, as lib/mocap/kinematics.cpp does it, from the
// skeleton `tclvm explore` exported:
//  - a bone's `axis` angles give C (its local frame), the frame's dof values give M in
//    `dof` order, its world rotation is R = R_parent C M C^-1;
//  - a bone starts where its parent ends (the root position for the root's children)
//    and ends at start + R (direction * length).
// joints(): joint 0 the root, joint 1 + b the end of bone b (kinematics.h: joint_positions).
var tclvm = typeof tclvm !== 'undefined' ? tclvm : {};
tclvm.kinematics = (function () {
  'use strict';
  const L = tclvm.linalg;

  function ForwardKinematics(skeleton) {
    const scale = skeleton.angles_in_degrees ? Math.PI / 180 : 1;
    this.skeleton = skeleton;
    this.scale = scale;
    this.rootTranslation = [-1, -1, -1];
    this.rootRotations = [];
    let channel = 0;
    for (const token of skeleton.root_order) {
      const kind = token[0].toUpperCase();
      if (token.length !== 2 || (kind !== 'T' && kind !== 'R'))
        throw new Error("root order token '" + token + "' is not one of TX TY TZ RX RY RZ");
      if (kind === 'T') this.rootTranslation[L.axisIndex(token[1])] = channel;
      else this.rootRotations.push([token[1], channel]);
      ++channel;
    }
    this.rootC = L.eulerMatrix(skeleton.root_axis, skeleton.root_orientation.map((a) => a * scale));
    this.rootCinv = L.transpose(this.rootC);
    this.C = [];
    this.Cinv = [];
    this.offset = [];
    for (const bone of skeleton.bones) {
      const C = L.eulerMatrix(bone.axis_order, bone.axis.map((a) => a * scale));
      this.C.push(C);
      this.Cinv.push(L.transpose(C));
      for (const dof of bone.dofs)
        if (dof.length !== 2 || dof[0] !== 'r') throw new Error("bone '" + bone.name + "' has dof '" + dof + "'");
      this.offset.push(bone.dofs.length ? channel : -1);
      channel += bone.dofs.length;
    }
    this.channelCount = channel;
    // Parent before child, walking the hierarchy depth-first from the root.
    this.order = [];
    const stack = skeleton.root_children.slice().reverse();
    while (stack.length) {
      const b = stack.pop();
      this.order.push(b);
      const children = skeleton.bones[b].children;
      for (let i = children.length - 1; i >= 0; --i) stack.push(children[i]);
    }
    if (this.order.length !== skeleton.bones.length)
      throw new Error('the hierarchy reaches ' + this.order.length + ' of ' + skeleton.bones.length + ' bones');
  }

  // World position of every joint for one channel vector: [[x, y, z], ...].
  ForwardKinematics.prototype.joints = function (x) {
    if (x.length !== this.channelCount)
      throw new Error('channel vector has ' + x.length + ' values, the skeleton ' + this.channelCount);
    const sk = this.skeleton, s = this.scale;
    const root = sk.root_position.slice();
    for (let a = 0; a < 3; ++a) if (this.rootTranslation[a] >= 0) root[a] += x[this.rootTranslation[a]];
    let M = L.identity();
    for (const [axis, ch] of this.rootRotations) M = L.mul(L.axisRotation(axis, x[ch] * s), M);
    const rootR = L.mul(L.mul(this.rootC, M), this.rootCinv);
    const B = sk.bones.length;
    const R = new Array(B), end = new Array(B);
    for (const b of this.order) {
      const bone = sk.bones[b];
      let local = L.identity();
      if (bone.dofs.length) {
        let Mb = L.identity();
        for (let d = 0; d < bone.dofs.length; ++d)
          Mb = L.mul(L.axisRotation(bone.dofs[d][1], x[this.offset[b] + d] * s), Mb);
        local = L.mul(L.mul(this.C[b], Mb), this.Cinv[b]);
      }
      R[b] = L.mul(bone.parent < 0 ? rootR : R[bone.parent], local);
      const start = bone.parent < 0 ? root : end[bone.parent];
      end[b] = L.add(start, L.apply(R[b], L.scale(bone.direction, bone.length)));
    }
    return [root].concat(end);
  };

  // Joint 1 + b hangs from joint 1 + parent(b), or from the root (joint 0).
  function parents(skeleton) {
    return [-1].concat(skeleton.bones.map((b) => b.parent + 1));
  }

  return { ForwardKinematics, parents };
})();
