//! `cargo run -p salt-embed-example`: embeds Salt both ways and prints
//! what each path computed.

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let r = salt_embed_example::run()?;
    println!("Salt interpreter, Ci of point 0: {:?}", r.interp[0]);
    match (&r.salt_gpu, &r.own_device, &r.adapter) {
        (Some(g), Some(o), Some(a)) => {
            println!("Salt GPU runtime ({a}): {:?}", g[0]);
            println!("application's own wgpu device:  {:?}", o[0]);
        }
        _ => println!("no GPU adapter: the GPU paths did not run"),
    }
    std::fs::write("embed.rgba", &r.image)?;
    println!("wrote embed.rgba (64x64 RGBA8 of the default sphere)");
    Ok(())
}
