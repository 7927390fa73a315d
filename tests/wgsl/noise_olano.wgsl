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
    let _e7 = i32(_e2);
    let _e10 = i32((_e2 + 1f));
    let _e11 = (_e4 - 1f);
    let _e15 = (_e5 - 1f);
    let _e19 = abs(61i);
    let _e20 = (_e19 == 0i);
    let _e21 = select(_e19, 1i, _e20);
    let _e22 = (i32(_e3) % _e21);
    let _e26 = select(select(_e22, (_e22 + _e21), (_e22 < 0i)), 0i, _e20);
    let _e30 = abs(61i);
    let _e31 = (_e30 == 0i);
    let _e32 = select(_e30, 1i, _e31);
    let _e33 = ((_e26 * _e26) % _e32);
    let _e37 = select(select(_e33, (_e33 + _e32), (_e33 < 0i)), 0i, _e31);
    let _e41 = abs(61i);
    let _e42 = (_e41 == 0i);
    let _e43 = select(_e41, 1i, _e42);
    let _e44 = ((_e7 + _e37) % _e43);
    let _e48 = select(select(_e44, (_e44 + _e43), (_e44 < 0i)), 0i, _e42);
    let _e52 = abs(61i);
    let _e53 = (_e52 == 0i);
    let _e54 = select(_e52, 1i, _e53);
    let _e55 = ((_e48 * _e48) % _e54);
    let _e59 = select(select(_e55, (_e55 + _e54), (_e55 < 0i)), 0i, _e53);
    let _e63 = -(_e4);
    let t64_ = select(_e4, _e63, ((_e59 & 1i) == 1i));
    let _e68 = -(_e5);
    let t69_ = select(_e5, _e68, ((_e59 & 2i) != 0i));
    let _e70 = (t64_ + t69_);
    let _e74 = abs(61i);
    let _e75 = (_e74 == 0i);
    let _e76 = select(_e74, 1i, _e75);
    let _e77 = ((_e10 + _e37) % _e76);
    let _e81 = select(select(_e77, (_e77 + _e76), (_e77 < 0i)), 0i, _e75);
    let _e85 = abs(61i);
    let _e86 = (_e85 == 0i);
    let _e87 = select(_e85, 1i, _e86);
    let _e88 = ((_e81 * _e81) % _e87);
    let _e92 = select(select(_e88, (_e88 + _e87), (_e88 < 0i)), 0i, _e86);
    let _e95 = -(_e11);
    let t96_ = select(_e11, _e95, ((_e92 & 1i) == 1i));
    let t99_ = select(_e5, _e68, ((_e92 & 2i) != 0i));
    let _e103 = abs(61i);
    let _e104 = (_e103 == 0i);
    let _e105 = select(_e103, 1i, _e104);
    let _e106 = (i32((_e3 + 1f)) % _e105);
    let _e110 = select(select(_e106, (_e106 + _e105), (_e106 < 0i)), 0i, _e104);
    let _e114 = abs(61i);
    let _e115 = (_e114 == 0i);
    let _e116 = select(_e114, 1i, _e115);
    let _e117 = ((_e110 * _e110) % _e116);
    let _e121 = select(select(_e117, (_e117 + _e116), (_e117 < 0i)), 0i, _e115);
    let _e125 = abs(61i);
    let _e126 = (_e125 == 0i);
    let _e127 = select(_e125, 1i, _e126);
    let _e128 = ((_e7 + _e121) % _e127);
    let _e132 = select(select(_e128, (_e128 + _e127), (_e128 < 0i)), 0i, _e126);
    let _e136 = abs(61i);
    let _e137 = (_e136 == 0i);
    let _e138 = select(_e136, 1i, _e137);
    let _e139 = ((_e132 * _e132) % _e138);
    let _e143 = select(select(_e139, (_e139 + _e138), (_e139 < 0i)), 0i, _e137);
    let t146_ = select(_e4, _e63, ((_e143 & 1i) == 1i));
    let _e149 = -(_e15);
    let t150_ = select(_e15, _e149, ((_e143 & 2i) != 0i));
    let _e151 = (t146_ + t150_);
    let _e155 = abs(61i);
    let _e156 = (_e155 == 0i);
    let _e157 = select(_e155, 1i, _e156);
    let _e158 = ((_e10 + _e121) % _e157);
    let _e162 = select(select(_e158, (_e158 + _e157), (_e158 < 0i)), 0i, _e156);
    let _e166 = abs(61i);
    let _e167 = (_e166 == 0i);
    let _e168 = select(_e166, 1i, _e167);
    let _e169 = ((_e162 * _e162) % _e168);
    let _e173 = select(select(_e169, (_e169 + _e168), (_e169 < 0i)), 0i, _e167);
    let t176_ = select(_e11, _e95, ((_e173 & 1i) == 1i));
    let t179_ = select(_e15, _e149, ((_e173 & 2i) != 0i));
    let _e190 = (((_e4 * _e4) * _e4) * ((_e4 * ((_e4 * 6f) - 15f)) + 10f));
    let _e193 = (_e70 + (_e190 * ((t96_ + t99_) - _e70)));
    return (_e193 + ((((_e5 * _e5) * _e5) * ((_e5 * ((_e5 * 6f) - 15f)) + 10f)) * ((_e151 + (_e190 * ((t176_ + t179_) - _e151))) - _e193)));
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
