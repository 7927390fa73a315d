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

@compute @workgroup_size(64, 1, 1) 
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    var point: u32;
    var v_f: f32;
    var v_s: f32;
    var v_t: f32;
    var v_Ci: vec3<f32>;
    var v_Oi: vec3<f32>;
    var v_f_u: f32;
    var v_f_v: f32;
    var v_s_u: f32;
    var v_s_v: f32;
    var v_t_u: f32;
    var v_t_v: f32;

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
    let _e36 = inputs[((5u * _e28) + _e32)];
    let _e39 = info.n;
    let _e43 = point;
    let _e47 = inputs[((6u * _e39) + _e43)];
    let _e50 = info.n;
    let _e54 = point;
    let _e58 = inputs[((1u * _e50) + _e54)];
    let _e61 = info.n;
    let _e65 = point;
    let _e69 = inputs[((7u * _e61) + _e65)];
    let _e72 = info.n;
    let _e76 = point;
    let _e80 = inputs[((8u * _e72) + _e76)];
    let _e82 = (_e25 * _e25);
    v_Ci = vec3<f32>(((((_e36 * _e25) + (_e25 * _e36)) * _e58) + (_e82 * _e69)), ((((_e47 * _e25) + (_e25 * _e47)) * _e58) + (_e82 * _e80)), 0f);
    v_Oi = vec3(1f);
    let _e101 = v_Ci;
    let _e105 = info.n;
    let _e109 = point;
    outputs[((0u * _e105) + _e109)] = _e101.x;
    let _e116 = info.n;
    let _e120 = point;
    outputs[((1u * _e116) + _e120)] = _e101.y;
    let _e127 = info.n;
    let _e131 = point;
    outputs[((2u * _e127) + _e131)] = _e101.z;
    let _e136 = v_Oi;
    let _e140 = info.n;
    let _e144 = point;
    outputs[((3u * _e140) + _e144)] = _e136.x;
    let _e151 = info.n;
    let _e155 = point;
    outputs[((4u * _e151) + _e155)] = _e136.y;
    let _e162 = info.n;
    let _e166 = point;
    outputs[((5u * _e162) + _e166)] = _e136.z;
}
