struct SaltInfo {
    n: u32,
    row: u32,
    budget: u32,
    missing: u32,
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
    let _e19 = info.n;
    let _e23 = point;
    let _e27 = inputs[((0u * _e19) + _e23)];
    let _e30 = info.n;
    let _e34 = point;
    let _e38 = inputs[((5u * _e30) + _e34)];
    let _e41 = info.n;
    let _e45 = point;
    let _e49 = inputs[((6u * _e41) + _e45)];
    v_s = _e27;
    v_s_u = _e38;
    v_s_v = _e49;
    let _e55 = info.n;
    let _e59 = point;
    let _e63 = inputs[((1u * _e55) + _e59)];
    let _e66 = info.n;
    let _e70 = point;
    let _e74 = inputs[((7u * _e66) + _e70)];
    let _e77 = info.n;
    let _e81 = point;
    let _e85 = inputs[((8u * _e77) + _e81)];
    v_t = _e63;
    v_t_u = _e74;
    v_t_v = _e85;
    v_Ci = vec3(0f);
    let _e94 = info.n;
    let _e98 = point;
    let _e102 = inputs[((2u * _e94) + _e98)];
    let _e105 = info.n;
    let _e109 = point;
    let _e113 = inputs[((3u * _e105) + _e109)];
    let _e116 = info.n;
    let _e120 = point;
    let _e124 = inputs[((4u * _e116) + _e120)];
    v_Oi = vec3<f32>(_e102, _e113, _e124);
    let _e128 = v_s;
    let _e130 = v_s_u;
    let _e132 = v_s_v;
    let _e134 = v_s;
    let _e136 = v_s_u;
    let _e138 = v_s_v;
    let _e139 = (_e128 * _e134);
    let _e147 = v_t;
    let _e149 = v_t_u;
    let _e151 = v_t_v;
    v_f = (_e139 * _e147);
    v_f_u = ((((_e130 * _e134) + (_e128 * _e136)) * _e147) + (_e139 * _e149));
    v_f_v = ((((_e132 * _e134) + (_e128 * _e138)) * _e147) + (_e139 * _e151));
    let _e165 = v_f_u;
    let _e173 = v_f_v;
    v_Ci = vec3<f32>(_e165, _e173, 0f);
    v_Oi = vec3(1f);
    let _e181 = v_Ci;
    let _e185 = info.n;
    let _e189 = point;
    outputs[((0u * _e185) + _e189)] = _e181.x;
    let _e196 = info.n;
    let _e200 = point;
    outputs[((1u * _e196) + _e200)] = _e181.y;
    let _e207 = info.n;
    let _e211 = point;
    outputs[((2u * _e207) + _e211)] = _e181.z;
    let _e216 = v_Oi;
    let _e220 = info.n;
    let _e224 = point;
    outputs[((3u * _e220) + _e224)] = _e216.x;
    let _e231 = info.n;
    let _e235 = point;
    outputs[((4u * _e231) + _e235)] = _e216.y;
    let _e242 = info.n;
    let _e246 = point;
    outputs[((5u * _e242) + _e246)] = _e216.z;
}
