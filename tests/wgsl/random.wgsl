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
    let _e55 = ((((_e28 ^ bitcast<i32>((bitcast<u32>(_e28) >> 16u))) * 1664525i) + 1013904223i) + ((((_e30 ^ bitcast<i32>((bitcast<u32>(_e30) >> 16u))) * 1664525i) + 1013904223i) * (((_e32 ^ bitcast<i32>((bitcast<u32>(_e32) >> 16u))) * 1664525i) + 1013904223i)));
    let t64_ = (bitcast<u32>((_e55 ^ bitcast<i32>((bitcast<u32>(_e55) >> 16u)))) >> 8u);
    let _e72 = (_e25 + -135394716i);
    let _e74 = (1015568748i + (821568795i * _e72));
    let _e76 = (821568795i + (_e72 * _e74));
    let _e99 = ((((_e72 ^ bitcast<i32>((bitcast<u32>(_e72) >> 16u))) * 1664525i) + 1013904223i) + ((((_e74 ^ bitcast<i32>((bitcast<u32>(_e74) >> 16u))) * 1664525i) + 1013904223i) * (((_e76 ^ bitcast<i32>((bitcast<u32>(_e76) >> 16u))) * 1664525i) + 1013904223i)));
    let t107_ = (bitcast<u32>((_e99 ^ bitcast<i32>((bitcast<u32>(_e99) >> 16u)))) >> 8u);
    let _e114 = (_e25 + 742759912i);
    let _e116 = (1017233273i + (823233320i * _e114));
    let _e118 = (823233320i + (_e114 * _e116));
    let _e141 = ((((_e114 ^ bitcast<i32>((bitcast<u32>(_e114) >> 16u))) * 1664525i) + 1013904223i) + ((((_e116 ^ bitcast<i32>((bitcast<u32>(_e116) >> 16u))) * 1664525i) + 1013904223i) * (((_e118 ^ bitcast<i32>((bitcast<u32>(_e118) >> 16u))) * 1664525i) + 1013904223i)));
    let t149_ = (bitcast<u32>((_e141 ^ bitcast<i32>((bitcast<u32>(_e141) >> 16u)))) >> 8u);
    v_Ci = vec3<f32>((f32(bitcast<i32>(t64_)) * 0.000000059604645f), (f32(bitcast<i32>(t107_)) * 0.000000059604645f), (f32(bitcast<i32>(t149_)) * 0.000000059604645f));
    let _e156 = v_Ci;
    let _e160 = info.n;
    let _e164 = point;
    outputs[((0u * _e160) + _e164)] = _e156.x;
    let _e171 = info.n;
    let _e175 = point;
    outputs[((1u * _e171) + _e175)] = _e156.y;
    let _e182 = info.n;
    let _e186 = point;
    outputs[((2u * _e182) + _e186)] = _e156.z;
}
