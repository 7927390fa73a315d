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
@group(0) @binding(6) 
var noise_texture0_: texture_2d<f32>;
@group(0) @binding(7) 
var noise_sampler0_: sampler;

fn salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_(p0_: f32, p1_: f32, p2_: f32) -> f32 {
    let _e4 = floor(p2_);
    let _e5 = (p2_ - _e4);
    let _e10 = abs(61i);
    let _e11 = (_e10 == 0i);
    let _e12 = select(_e10, 1i, _e11);
    let _e13 = (i32(_e4) % _e12);
    let _e17 = select(select(_e13, (_e13 + _e12), (_e13 < 0i)), 0i, _e11);
    let _e21 = abs(61i);
    let _e22 = (_e21 == 0i);
    let _e23 = select(_e21, 1i, _e22);
    let _e24 = ((_e17 * _e17) % _e23);
    let _e32 = (p0_ * 4f);
    let _e43 = textureSampleLevel(noise_texture0_, noise_sampler0_, vec2<f32>(((_e32 + 0.5f) / 244f), ((((p1_ + f32(select(select(_e24, (_e24 + _e23), (_e24 < 0i)), 0i, _e22))) * 4f) + 0.5f) / 244f)), 0.0);
    let _e44 = _e43.xyz;
    let _e49 = (_e44.x + (_e44.y * (_e5 - 0f)));
    let _e55 = abs(61i);
    let _e56 = (_e55 == 0i);
    let _e57 = select(_e55, 1i, _e56);
    let _e58 = (i32((_e4 + 1f)) % _e57);
    let _e62 = select(select(_e58, (_e58 + _e57), (_e58 < 0i)), 0i, _e56);
    let _e66 = abs(61i);
    let _e67 = (_e66 == 0i);
    let _e68 = select(_e66, 1i, _e67);
    let _e69 = ((_e62 * _e62) % _e68);
    let _e86 = textureSampleLevel(noise_texture0_, noise_sampler0_, vec2<f32>(((_e32 + 0.5f) / 244f), ((((p1_ + f32(select(select(_e69, (_e69 + _e68), (_e69 < 0i)), 0i, _e67))) * 4f) + 0.5f) / 244f)), 0.0);
    let _e87 = _e86.xyz;
    return ((((_e49 + ((((_e5 * _e5) * _e5) * ((_e5 * ((_e5 * 6f) - 15f)) + 10f)) * ((_e87.x + (_e87.y * (_e5 - 1f))) - _e49))) * 0.6666667f) * 0.5f) + 0.5f);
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
    let _e45 = v_t;
    let _e49 = (vec3<f32>(_e43, _e45, 0f) * 4f);
    let _e53 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_(_e49.x, _e49.y, _e49.z);
    let _e60 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_((_e49.x + 31.416f), (_e49.y + 47.853f), (_e49.z + 12.679f));
    let _e67 = salt_noise_gcorner_fquintic_hmod61_etexturehardware_t4_3_((_e49.x + -19.313f), (_e49.y + 7.219f), (_e49.z + 61.731f));
    v_Ci = vec3<f32>(_e53, _e60, _e67);
    let _e71 = v_Ci;
    let _e75 = info.n;
    let _e79 = point;
    outputs[((0u * _e75) + _e79)] = _e71.x;
    let _e86 = info.n;
    let _e90 = point;
    outputs[((1u * _e86) + _e90)] = _e71.y;
    let _e97 = info.n;
    let _e101 = point;
    outputs[((2u * _e97) + _e101)] = _e71.z;
}
