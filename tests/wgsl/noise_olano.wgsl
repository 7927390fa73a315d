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
    let _e17 = abs(61i);
    let _e18 = (_e17 == 0i);
    let _e19 = select(_e17, 1i, _e18);
    let _e20 = (_e12 % _e19);
    let _e24 = select(select(_e20, (_e20 + _e19), (_e20 < 0i)), 0i, _e18);
    let _e28 = abs(61i);
    let _e29 = (_e28 == 0i);
    let _e30 = select(_e28, 1i, _e29);
    let _e31 = ((_e24 * _e24) % _e30);
    let _e35 = select(select(_e31, (_e31 + _e30), (_e31 < 0i)), 0i, _e29);
    let _e39 = abs(61i);
    let _e40 = (_e39 == 0i);
    let _e41 = select(_e39, 1i, _e40);
    let _e42 = ((_e9 + _e35) % _e41);
    let _e46 = select(select(_e42, (_e42 + _e41), (_e42 < 0i)), 0i, _e40);
    let _e50 = abs(61i);
    let _e51 = (_e50 == 0i);
    let _e52 = select(_e50, 1i, _e51);
    let _e53 = ((_e46 * _e46) % _e52);
    let _e57 = select(select(_e53, (_e53 + _e52), (_e53 < 0i)), 0i, _e51);
    let _e61 = abs(61i);
    let _e62 = (_e61 == 0i);
    let _e63 = select(_e61, 1i, _e62);
    let _e64 = ((_e11 + _e35) % _e63);
    let _e68 = select(select(_e64, (_e64 + _e63), (_e64 < 0i)), 0i, _e62);
    let _e72 = abs(61i);
    let _e73 = (_e72 == 0i);
    let _e74 = select(_e72, 1i, _e73);
    let _e75 = ((_e68 * _e68) % _e74);
    let _e79 = select(select(_e75, (_e75 + _e74), (_e75 < 0i)), 0i, _e73);
    let _e82 = abs(61i);
    let _e83 = (_e82 == 0i);
    let _e84 = select(_e82, 1i, _e83);
    let _e85 = ((_e12 + 1i) % _e84);
    let _e89 = select(select(_e85, (_e85 + _e84), (_e85 < 0i)), 0i, _e83);
    let _e93 = abs(61i);
    let _e94 = (_e93 == 0i);
    let _e95 = select(_e93, 1i, _e94);
    let _e96 = ((_e89 * _e89) % _e95);
    let _e100 = select(select(_e96, (_e96 + _e95), (_e96 < 0i)), 0i, _e94);
    let _e104 = abs(61i);
    let _e105 = (_e104 == 0i);
    let _e106 = select(_e104, 1i, _e105);
    let _e107 = ((_e9 + _e100) % _e106);
    let _e111 = select(select(_e107, (_e107 + _e106), (_e107 < 0i)), 0i, _e105);
    let _e115 = abs(61i);
    let _e116 = (_e115 == 0i);
    let _e117 = select(_e115, 1i, _e116);
    let _e118 = ((_e111 * _e111) % _e117);
    let _e122 = select(select(_e118, (_e118 + _e117), (_e118 < 0i)), 0i, _e116);
    let _e126 = abs(61i);
    let _e127 = (_e126 == 0i);
    let _e128 = select(_e126, 1i, _e127);
    let _e129 = ((_e11 + _e100) % _e128);
    let _e133 = select(select(_e129, (_e129 + _e128), (_e129 < 0i)), 0i, _e127);
    let _e137 = abs(61i);
    let _e138 = (_e137 == 0i);
    let _e139 = select(_e137, 1i, _e138);
    let _e140 = ((_e133 * _e133) % _e139);
    let _e144 = select(select(_e140, (_e140 + _e139), (_e140 < 0i)), 0i, _e138);
    let t149_ = bitcast<i32>((bitcast<u32>(_e57) << 31u));
    let t160_ = bitcast<i32>((bitcast<u32>(_e57) << 30u));
    let _e167 = (bitcast<f32>((bitcast<u32>(_e4) ^ (bitcast<u32>(t149_) & 2147483648u))) + bitcast<f32>((bitcast<u32>(_e5) ^ (bitcast<u32>(t160_) & 2147483648u))));
    let t171_ = bitcast<i32>((bitcast<u32>(_e79) << 31u));
    let t181_ = bitcast<i32>((bitcast<u32>(_e79) << 30u));
    let t192_ = bitcast<i32>((bitcast<u32>(_e122) << 31u));
    let t202_ = bitcast<i32>((bitcast<u32>(_e122) << 30u));
    let _e209 = (bitcast<f32>((bitcast<u32>(_e4) ^ (bitcast<u32>(t192_) & 2147483648u))) + bitcast<f32>((bitcast<u32>(_e8) ^ (bitcast<u32>(t202_) & 2147483648u))));
    let t213_ = bitcast<i32>((bitcast<u32>(_e144) << 31u));
    let t223_ = bitcast<i32>((bitcast<u32>(_e144) << 30u));
    let _e238 = (((_e4 * _e4) * _e4) * fma(_e4, fma(_e4, 6f, -15f), 10f));
    let _e240 = fma(_e238, ((bitcast<f32>((bitcast<u32>(_e7) ^ (bitcast<u32>(t171_) & 2147483648u))) + bitcast<f32>((bitcast<u32>(_e5) ^ (bitcast<u32>(t181_) & 2147483648u)))) - _e167), _e167);
    return fma((((_e5 * _e5) * _e5) * fma(_e5, fma(_e5, 6f, -15f), 10f)), (fma(_e238, ((bitcast<f32>((bitcast<u32>(_e7) ^ (bitcast<u32>(t213_) & 2147483648u))) + bitcast<f32>((bitcast<u32>(_e8) ^ (bitcast<u32>(t223_) & 2147483648u)))) - _e209), _e209) - _e240), _e240);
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
