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
@group(0) @binding(4) 
var<storage> point_ids: array<u32>;
@group(0) @binding(5) 
var<storage, read_write> status: array<u32>;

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
    let t65_ = bitcast<i32>((bitcast<u32>(_e59) >> (bitcast<u32>(0i) & 31u)));
    let _e69 = -(_e4);
    let t76_ = bitcast<i32>((bitcast<u32>(_e59) >> (bitcast<u32>(1i) & 31u)));
    let _e79 = -(_e5);
    let _e81 = (select(_e4, _e69, ((t65_ & 1i) == 1i)) + select(_e5, _e79, ((t76_ & 1i) == 1i)));
    let _e85 = abs(61i);
    let _e86 = (_e85 == 0i);
    let _e87 = select(_e85, 1i, _e86);
    let _e88 = ((_e10 + _e37) % _e87);
    let _e92 = select(select(_e88, (_e88 + _e87), (_e88 < 0i)), 0i, _e86);
    let _e96 = abs(61i);
    let _e97 = (_e96 == 0i);
    let _e98 = select(_e96, 1i, _e97);
    let _e99 = ((_e92 * _e92) % _e98);
    let _e103 = select(select(_e99, (_e99 + _e98), (_e99 < 0i)), 0i, _e97);
    let t109_ = bitcast<i32>((bitcast<u32>(_e103) >> (bitcast<u32>(0i) & 31u)));
    let _e112 = -(_e11);
    let t119_ = bitcast<i32>((bitcast<u32>(_e103) >> (bitcast<u32>(1i) & 31u)));
    let _e126 = abs(61i);
    let _e127 = (_e126 == 0i);
    let _e128 = select(_e126, 1i, _e127);
    let _e129 = (i32((_e3 + 1f)) % _e128);
    let _e133 = select(select(_e129, (_e129 + _e128), (_e129 < 0i)), 0i, _e127);
    let _e137 = abs(61i);
    let _e138 = (_e137 == 0i);
    let _e139 = select(_e137, 1i, _e138);
    let _e140 = ((_e133 * _e133) % _e139);
    let _e144 = select(select(_e140, (_e140 + _e139), (_e140 < 0i)), 0i, _e138);
    let _e148 = abs(61i);
    let _e149 = (_e148 == 0i);
    let _e150 = select(_e148, 1i, _e149);
    let _e151 = ((_e7 + _e144) % _e150);
    let _e155 = select(select(_e151, (_e151 + _e150), (_e151 < 0i)), 0i, _e149);
    let _e159 = abs(61i);
    let _e160 = (_e159 == 0i);
    let _e161 = select(_e159, 1i, _e160);
    let _e162 = ((_e155 * _e155) % _e161);
    let _e166 = select(select(_e162, (_e162 + _e161), (_e162 < 0i)), 0i, _e160);
    let t172_ = bitcast<i32>((bitcast<u32>(_e166) >> (bitcast<u32>(0i) & 31u)));
    let t181_ = bitcast<i32>((bitcast<u32>(_e166) >> (bitcast<u32>(1i) & 31u)));
    let _e184 = -(_e15);
    let _e186 = (select(_e4, _e69, ((t172_ & 1i) == 1i)) + select(_e15, _e184, ((t181_ & 1i) == 1i)));
    let _e190 = abs(61i);
    let _e191 = (_e190 == 0i);
    let _e192 = select(_e190, 1i, _e191);
    let _e193 = ((_e10 + _e144) % _e192);
    let _e197 = select(select(_e193, (_e193 + _e192), (_e193 < 0i)), 0i, _e191);
    let _e201 = abs(61i);
    let _e202 = (_e201 == 0i);
    let _e203 = select(_e201, 1i, _e202);
    let _e204 = ((_e197 * _e197) % _e203);
    let _e208 = select(select(_e204, (_e204 + _e203), (_e204 < 0i)), 0i, _e202);
    let t214_ = bitcast<i32>((bitcast<u32>(_e208) >> (bitcast<u32>(0i) & 31u)));
    let t223_ = bitcast<i32>((bitcast<u32>(_e208) >> (bitcast<u32>(1i) & 31u)));
    let _e237 = (((_e4 * _e4) * _e4) * ((_e4 * ((_e4 * 6f) - 15f)) + 10f));
    let _e240 = (_e81 + (_e237 * ((select(_e11, _e112, ((t109_ & 1i) == 1i)) + select(_e5, _e79, ((t119_ & 1i) == 1i))) - _e81)));
    return ((_e240 + ((((_e5 * _e5) * _e5) * ((_e5 * ((_e5 * 6f) - 15f)) + 10f)) * ((_e186 + (_e237 * ((select(_e11, _e112, ((t214_ & 1i) == 1i)) + select(_e15, _e184, ((t223_ & 1i) == 1i))) - _e186))) - _e240))) * 1f);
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
    v_Ci = vec3(0f);
    let _e20 = info.n;
    let _e24 = point;
    let _e28 = inputs[((0u * _e20) + _e24)];
    v_s = _e28;
    let _e32 = info.n;
    let _e36 = point;
    let _e40 = inputs[((1u * _e32) + _e36)];
    v_t = _e40;
    let _e43 = v_s;
    let _e45 = (_e43 * 8f);
    let _e47 = v_t;
    let _e49 = (_e47 * 8f);
    let _e50 = salt_snoise_olano_2_(_e45, _e49);
    let _e55 = salt_snoise_olano_2_((_e45 + 31.416f), (_e49 + 47.853f));
    let _e60 = salt_snoise_olano_2_((_e45 + -19.313f), (_e49 + 7.219f));
    v_Ci = vec3<f32>(_e50, _e55, _e60);
    let _e64 = v_Ci;
    let _e68 = info.n;
    let _e72 = point;
    outputs[((0u * _e68) + _e72)] = _e64.x;
    let _e79 = info.n;
    let _e83 = point;
    outputs[((1u * _e79) + _e83)] = _e64.y;
    let _e90 = info.n;
    let _e94 = point;
    outputs[((2u * _e90) + _e94)] = _e64.z;
}
