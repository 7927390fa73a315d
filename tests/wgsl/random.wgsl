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

@compute @workgroup_size(64, 1, 1) 
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    var point: u32;
    var v_Ci: vec3<f32>;

    let _e5 = info.row;
    point = (gid.x + (gid.y * _e5));
    let _e11 = info.n;
    let _e13 = point;
    if (_e13 >= _e11) {
        return;
    }
    let _e17 = point;
    let _e19 = point_ids[_e17];
    let _e25 = ((bitcast<i32>(_e19) * 1664525i) + 1013904223i);
    let _e28 = (_e25 + -234409934i);
    let _e30 = (1013904223i + (819904270i * _e28));
    let _e32 = (819904270i + (_e28 * _e30));
    let _e61 = ((((_e28 ^ bitcast<i32>((bitcast<u32>(_e28) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + ((((_e30 ^ bitcast<i32>((bitcast<u32>(_e30) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) * (((_e32 ^ bitcast<i32>((bitcast<u32>(_e32) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i)));
    let t74_ = (bitcast<u32>((_e61 ^ bitcast<i32>((bitcast<u32>(_e61) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    let _e82 = (_e25 + -135394716i);
    let _e84 = (1015568748i + (821568795i * _e82));
    let _e86 = (821568795i + (_e82 * _e84));
    let _e115 = ((((_e82 ^ bitcast<i32>((bitcast<u32>(_e82) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + ((((_e84 ^ bitcast<i32>((bitcast<u32>(_e84) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) * (((_e86 ^ bitcast<i32>((bitcast<u32>(_e86) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i)));
    let t127_ = (bitcast<u32>((_e115 ^ bitcast<i32>((bitcast<u32>(_e115) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    let _e134 = (_e25 + 742759912i);
    let _e136 = (1017233273i + (823233320i * _e134));
    let _e138 = (823233320i + (_e134 * _e136));
    let _e167 = ((((_e134 ^ bitcast<i32>((bitcast<u32>(_e134) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) + ((((_e136 ^ bitcast<i32>((bitcast<u32>(_e136) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i) * (((_e138 ^ bitcast<i32>((bitcast<u32>(_e138) >> (bitcast<u32>(16i) & 31u)))) * 1664525i) + 1013904223i)));
    let t179_ = (bitcast<u32>((_e167 ^ bitcast<i32>((bitcast<u32>(_e167) >> (bitcast<u32>(16i) & 31u))))) >> (bitcast<u32>(8i) & 31u));
    v_Ci = vec3<f32>((f32(bitcast<i32>(t74_)) * 0.000000059604645f), (f32(bitcast<i32>(t127_)) * 0.000000059604645f), (f32(bitcast<i32>(t179_)) * 0.000000059604645f));
    let _e186 = v_Ci;
    let _e190 = info.n;
    let _e194 = point;
    outputs[((0u * _e190) + _e194)] = _e186.x;
    let _e201 = info.n;
    let _e205 = point;
    outputs[((1u * _e201) + _e205)] = _e186.y;
    let _e212 = info.n;
    let _e216 = point;
    outputs[((2u * _e212) + _e216)] = _e186.z;
}
