/* tessera_shade.attribute_flag: Ci = (user:foo, option user:pass == "beauty", missing). */
surface printquery() {
  float foo = -1, missing = 0;
  string pass = "";
  attribute("user:foo", foo);
  option("user:pass", pass);
  Ci = color(foo, pass == "beauty" ? 1 : 0, attribute("user:missing", missing));
}
