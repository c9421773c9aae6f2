"""The hand as its `.hand` file states it: the models (`Hand`, fingers, joints, contacts),
the catalogs of joint kinds and contact types, and step 2, the structural mobility of eq. (2)."""
