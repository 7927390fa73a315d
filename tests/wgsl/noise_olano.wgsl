struct SaltInfo {
    n: u32,
    row: u32,
    budget: u32,
}

@group(0) @binding(0) 
var<uniform> info: SaltInfo;
@group(0) @binding(1) 
var<storage> inputs: array<f32>;
@group(0) @binding(2) 
var<storage> uniforms: array<f32>;
@group(0) @binding(3) 
var<storage, read_write> outputs: array<f32>;

fn salt_snoise_olano_2_(p0_: f32, p1_: f32) -> f32 {
    let _e2 = floor(p0_);
    let _e3 = floor(p1_);
    let _e4 = (p0_ - _e2);
    let _e5 = (p1_ - _e3);
    let _e7 = (_e4 - 1f);
    let _e8 = (_e5 - 1f);
    let _e9 = i32(_e2);
    let _e11 = (_e9 + 1i);
    let _e12 = i32(_e3);
    let _e18 = abs(61i);
    let _e19 = (_e18 == 0i);
    let _e20 = select(_e18, 1i, _e19);
    let _e21 = (_e12 % _e20);
    let _e25 = select(select(_e21, (_e21 + _e20), (_e21 < 0i)), 0i, _e19);
    let _e29 = abs(61i);
    let _e30 = (_e29 == 0i);
    let _e31 = select(_e29, 1i, _e30);
    let _e32 = ((_e25 * _e25) % _e31);
    let _e36 = select(select(_e32, (_e32 + _e31), (_e32 < 0i)), 0i, _e30);
    let _e40 = abs(61i);
    let _e41 = (_e40 == 0i);
    let _e42 = select(_e40, 1i, _e41);
    let _e43 = ((_e9 + _e36) % _e42);
    let _e47 = select(select(_e43, (_e43 + _e42), (_e43 < 0i)), 0i, _e41);
    let _e51 = abs(61i);
    let _e52 = (_e51 == 0i);
    let _e53 = select(_e51, 1i, _e52);
    let _e54 = ((_e47 * _e47) % _e53);
    let _e58 = select(select(_e54, (_e54 + _e53), (_e54 < 0i)), 0i, _e52);
    let _e62 = abs(61i);
    let _e63 = (_e62 == 0i);
    let _e64 = select(_e62, 1i, _e63);
    let _e65 = ((_e11 + _e36) % _e64);
    let _e69 = select(select(_e65, (_e65 + _e64), (_e65 < 0i)), 0i, _e63);
    let _e73 = abs(61i);
    let _e74 = (_e73 == 0i);
    let _e75 = select(_e73, 1i, _e74);
    let _e76 = ((_e69 * _e69) % _e75);
    let _e80 = select(select(_e76, (_e76 + _e75), (_e76 < 0i)), 0i, _e74);
    let _e83 = abs(61i);
    let _e84 = (_e83 == 0i);
    let _e85 = select(_e83, 1i, _e84);
    let _e86 = ((_e12 + 1i) % _e85);
    let _e90 = select(select(_e86, (_e86 + _e85), (_e86 < 0i)), 0i, _e84);
    let _e94 = abs(61i);
    let _e95 = (_e94 == 0i);
    let _e96 = select(_e94, 1i, _e95);
    let _e97 = ((_e90 * _e90) % _e96);
    let _e101 = select(select(_e97, (_e97 + _e96), (_e97 < 0i)), 0i, _e95);
    let _e105 = abs(61i);
    let _e106 = (_e105 == 0i);
    let _e107 = select(_e105, 1i, _e106);
    let _e108 = ((_e9 + _e101) % _e107);
    let _e112 = select(select(_e108, (_e108 + _e107), (_e108 < 0i)), 0i, _e106);
    let _e116 = abs(61i);
    let _e117 = (_e116 == 0i);
    let _e118 = select(_e116, 1i, _e117);
    let _e119 = ((_e112 * _e112) % _e118);
    let _e123 = select(select(_e119, (_e119 + _e118), (_e119 < 0i)), 0i, _e117);
    let _e127 = abs(61i);
    let _e128 = (_e127 == 0i);
    let _e129 = select(_e127, 1i, _e128);
    let _e130 = ((_e11 + _e101) % _e129);
    let _e134 = select(select(_e130, (_e130 + _e129), (_e130 < 0i)), 0i, _e128);
    let _e138 = abs(61i);
    let _e139 = (_e138 == 0i);
    let _e140 = select(_e138, 1i, _e139);
    let _e141 = ((_e134 * _e134) % _e140);
    let _e145 = select(select(_e141, (_e141 + _e140), (_e141 < 0i)), 0i, _e139);
    let _e148 = -(_e4);
    let t149_ = select(_e4, _e148, ((_e58 & 1i) != 0i));
    let _e153 = -(_e5);
    let t154_ = select(_e5, _e153, ((_e58 & 2i) != 0i));
    let _e155 = (t149_ + t154_);
    let _e158 = -(_e7);
    let t159_ = select(_e7, _e158, ((_e80 & 1i) != 0i));
    let t162_ = select(_e5, _e153, ((_e80 & 2i) != 0i));
    let t166_ = select(_e4, _e148, ((_e123 & 1i) != 0i));
    let _e169 = -(_e8);
    let t170_ = select(_e8, _e169, ((_e123 & 2i) != 0i));
    let _e171 = (t166_ + t170_);
    let t174_ = select(_e7, _e158, ((_e145 & 1i) != 0i));
    let t177_ = select(_e8, _e169, ((_e145 & 2i) != 0i));
    let _e188 = (((_e4 * _e4) * _e4) * ((_e4 * ((_e4 * 6f) - 15f)) + 10f));
    let _e191 = (_e155 + (_e188 * ((t159_ + t162_) - _e155)));
    return (_e191 + ((((_e5 * _e5) * _e5) * ((_e5 * ((_e5 * 6f) - 15f)) + 10f)) * ((_e171 + (_e188 * ((t174_ + t177_) - _e171))) - _e191)));
}

@compute @workgroup_size(64, 1, 1) 
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    var point: u32;
    var v_Ci: vec3<f32>;
    var v_s: f32;
    var v_t: f32;

    let _e5 = info.row;
    point = (gid.x + (gid.y * _e5));
    let _e11 = info.n;
    let _e13 = point;
    if (_e13 >= _e11) {
        return;
    }
    let _e17 = info.n;
    let _e21 = point;
    let _e25 = inputs[((0u * _e17) + _e21)];
    let _e28 = info.n;
    let _e32 = point;
    let _e36 = inputs[((1u * _e28) + _e32)];
    let _e38 = (_e25 * 8f);
    let _e39 = (_e36 * 8f);
    let _e40 = salt_snoise_olano_2_(_e38, _e39);
    let _e45 = salt_snoise_olano_2_((_e38 + 31.416f), (_e39 + 47.853f));
    let _e50 = salt_snoise_olano_2_((_e38 + -19.313f), (_e39 + 7.219f));
    v_Ci = vec3<f32>(_e40, _e45, _e50);
    let _e54 = v_Ci;
    let _e58 = info.n;
    let _e62 = point;
    outputs[((0u * _e58) + _e62)] = _e54.x;
    let _e69 = info.n;
    let _e73 = point;
    outputs[((1u * _e69) + _e73)] = _e54.y;
    let _e80 = info.n;
    let _e84 = point;
    outputs[((2u * _e80) + _e84)] = _e54.z;
}
