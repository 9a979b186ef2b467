// node materialx_validate.cjs CORE.cjs VALID.mtlx... --invalid BROKEN.mtlx...
// Reads each document with MaterialX (readFromXmlString) and runs Document.validate(); a valid
// one must pass, an --invalid one must fail. Exit 1 on any other outcome.
const fs = require('fs');
const [core, ...files] = process.argv.slice(2);
(async () => {
    const mx = await require(core)();
    let expectValid = true, failed = 0;
    for (const f of files) {
        if (f === '--invalid') { expectValid = false; continue; }
        const doc = mx.createDocument();
        await mx.readFromXmlString(doc, fs.readFileSync(f, 'utf8'));
        const ok = doc.validate();
        const bad = [];
        if (!ok) for (const e of doc.getChildren()) if (!e.validate()) bad.push(e.getName());
        const counts = `${doc.getNodeDefs().length} nodedefs, ${doc.getImplementations().length}` +
                       ` implementations, ${doc.getNodes().length} nodes`;
        console.log(`${f}: MaterialX ${mx.getVersionString()} validate() = ${ok} (${counts})` +
                    (bad.length ? `; invalid: ${bad.join(', ')}` : ''));
        if (ok !== expectValid) { console.log('  expected ' + expectValid); failed++; }
        if (expectValid && doc.getNodeDefs().length === 0) { console.log('  no nodedefs'); failed++; }
    }
    process.exit(failed ? 1 : 0);
})().catch(e => { console.log('error:', e); process.exit(1); });
