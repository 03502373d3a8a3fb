"""Every proxy and every property in the plugin's server-manager XML carries a
non-empty <Documentation> (issue 2), and every proxy shows in the InfoFusion menu or is
a reader or writer registered with ParaView's reader or writer factory."""
import glob
import sys
import xml.etree.ElementTree as ET

PROPERTY_TAGS = ("IntVectorProperty", "DoubleVectorProperty", "StringVectorProperty",
                 "InputProperty", "ProxyProperty", "IdTypeVectorProperty")
problems, checked = [], 0
files = sorted(glob.glob(sys.argv[1] + "/*.xml"))
if not files:
    sys.exit(f"no XML under {sys.argv[1]}")
for path in files:
    root = ET.parse(path).getroot()
    # Proxy definitions are the children of a ProxyGroup (a SubProxy's <Proxy> only names one).
    for group in root.iter("ProxyGroup"):
        for proxy in group:
            if not proxy.tag.endswith("Proxy") or proxy.tag in PROPERTY_TAGS or proxy.tag == "ProxyProperty":
                continue
            name = proxy.get("name")
            doc = proxy.find("Documentation")
            if doc is None or not "".join(doc.itertext()).strip():
                problems.append(f"{path}: proxy {name} has no Documentation")
            hints = proxy.find("Hints")
            # Representations are chosen in a view's representation list, not from a menu.
            if group.get("name") != "representations" and (
                    hints is None or all(hints.find(tag) is None for tag in
                                         ("ShowInMenu", "ReaderFactory", "WriterFactory"))):
                problems.append(f"{path}: proxy {name} is neither in a menu nor a registered "
                                "reader or writer")
            for prop in proxy:
                if prop.tag not in PROPERTY_TAGS or prop.get("panel_visibility") == "never":
                    continue
                checked += 1
                doc = prop.find("Documentation")
                if doc is None or not "".join(doc.itertext()).strip():
                    problems.append(f"{path}: {name}.{prop.get('name')} has no Documentation")
print(f"{len(files)} XML files, {checked} properties checked")
for p in problems:
    print("FAIL:", p)
sys.exit(1 if problems else 0)
