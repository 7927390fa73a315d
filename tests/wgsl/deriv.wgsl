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
    v_s = _e25;
    v_s_u = _e36;
    v_s_v = _e47;
    let _e53 = info.n;
    let _e57 = point;
    let _e61 = inputs[((1u * _e53) + _e57)];
    let _e64 = info.n;
    let _e68 = point;
    let _e72 = inputs[((7u * _e64) + _e68)];
    let _e75 = info.n;
    let _e79 = point;
    let _e83 = inputs[((8u * _e75) + _e79)];
    v_t = _e61;
    v_t_u = _e72;
    v_t_v = _e83;
    v_Ci = vec3(0f);
    let _e92 = info.n;
    let _e96 = point;
    let _e100 = inputs[((2u * _e92) + _e96)];
    let _e103 = info.n;
    let _e107 = point;
    let _e111 = inputs[((3u * _e103) + _e107)];
    let _e114 = info.n;
    let _e118 = point;
    let _e122 = inputs[((4u * _e114) + _e118)];
    v_Oi = vec3<f32>(_e100, _e111, _e122);
    let _e126 = v_s;
    let _e128 = v_s_u;
    let _e130 = v_s_v;
    let _e132 = v_s;
    let _e134 = v_s_u;
    let _e136 = v_s_v;
    let _e137 = (_e126 * _e132);
    let _e145 = v_t;
    let _e147 = v_t_u;
    let _e149 = v_t_v;
    v_f = (_e137 * _e145);
    v_f_u = ((((_e128 * _e132) + (_e126 * _e134)) * _e145) + (_e137 * _e147));
    v_f_v = ((((_e130 * _e132) + (_e126 * _e136)) * _e145) + (_e137 * _e149));
    let _e163 = v_f_u;
    let _e171 = v_f_v;
    v_Ci = vec3<f32>(_e163, _e171, 0f);
    v_Oi = vec3(1f);
    let _e179 = v_Ci;
    let _e183 = info.n;
    let _e187 = point;
    outputs[((0u * _e183) + _e187)] = _e179.x;
    let _e194 = info.n;
    let _e198 = point;
    outputs[((1u * _e194) + _e198)] = _e179.y;
    let _e205 = info.n;
    let _e209 = point;
    outputs[((2u * _e205) + _e209)] = _e179.z;
    let _e214 = v_Oi;
    let _e218 = info.n;
    let _e222 = point;
    outputs[((3u * _e218) + _e222)] = _e214.x;
    let _e229 = info.n;
    let _e233 = point;
    outputs[((4u * _e229) + _e233)] = _e214.y;
    let _e240 = info.n;
    let _e244 = point;
    outputs[((5u * _e240) + _e244)] = _e214.z;
}
