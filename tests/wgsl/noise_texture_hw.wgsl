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
@group(0) @binding(6) 
var noise_texture0_: texture_2d<f32>;
@group(0) @binding(7) 
var noise_sampler0_: sampler;

fn salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_(p0_: f32, p1_: f32, p2_: f32) -> f32 {
    let _e3 = floor(p2_);
    let _e4 = (p2_ - _e3);
    let _e5 = i32(_e3);
    let _e9 = abs(61i);
    let _e10 = (_e9 == 0i);
    let _e11 = select(_e9, 1i, _e10);
    let _e12 = (_e5 % _e11);
    let _e16 = select(select(_e12, (_e12 + _e11), (_e12 < 0i)), 0i, _e10);
    let _e20 = abs(61i);
    let _e21 = (_e20 == 0i);
    let _e22 = select(_e20, 1i, _e21);
    let _e23 = ((_e16 * _e16) % _e22);
    let _e31 = (p0_ * 4f);
    let _e42 = textureSampleLevel(noise_texture0_, noise_sampler0_, vec2<f32>(((_e31 + 0.5f) / 244f), ((((p1_ + f32(select(select(_e23, (_e23 + _e22), (_e23 < 0i)), 0i, _e21))) * 4f) + 0.5f) / 244f)), 0.0);
    let _e43 = _e42.xyz;
    let _e47 = (_e43.x + (_e43.y * _e4));
    let _e52 = abs(61i);
    let _e53 = (_e52 == 0i);
    let _e54 = select(_e52, 1i, _e53);
    let _e55 = ((_e5 + 1i) % _e54);
    let _e59 = select(select(_e55, (_e55 + _e54), (_e55 < 0i)), 0i, _e53);
    let _e63 = abs(61i);
    let _e64 = (_e63 == 0i);
    let _e65 = select(_e63, 1i, _e64);
    let _e66 = ((_e59 * _e59) % _e65);
    let _e83 = textureSampleLevel(noise_texture0_, noise_sampler0_, vec2<f32>(((_e31 + 0.5f) / 244f), ((((p1_ + f32(select(select(_e66, (_e66 + _e65), (_e66 < 0i)), 0i, _e64))) * 4f) + 0.5f) / 244f)), 0.0);
    let _e84 = _e83.xyz;
    return (((fma((((_e4 * _e4) * _e4) * fma(_e4, fma(_e4, 6f, -15f), 10f)), ((_e84.x + (_e84.y * (_e4 - 1f))) - _e47), _e47) * 0.6666667f) * 0.5f) + 0.5f);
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
    let _e18 = info.n;
    let _e22 = point;
    let _e26 = inputs[((0u * _e18) + _e22)];
    let _e29 = info.n;
    let _e33 = point;
    let _e37 = inputs[((1u * _e29) + _e33)];
    let _e40 = (vec3<f32>(_e26, _e37, 0f) * 4f);
    let _e44 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_(_e40.x, _e40.y, _e40.z);
    let _e51 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_((_e40.x + 31.416f), (_e40.y + 47.853f), (_e40.z + 12.679f));
    let _e58 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_((_e40.x + -19.313f), (_e40.y + 7.219f), (_e40.z + 61.731f));
    v_Ci = vec3<f32>(_e44, _e51, _e58);
    let _e62 = v_Ci;
    let _e66 = info.n;
    let _e70 = point;
    outputs[((0u * _e66) + _e70)] = _e62.x;
    let _e77 = info.n;
    let _e81 = point;
    outputs[((1u * _e77) + _e81)] = _e62.y;
    let _e88 = info.n;
    let _e92 = point;
    outputs[((2u * _e88) + _e92)] = _e62.z;
}
